"""Run-time fault injection (docs/faults.md): each fault, injected into a real rcc-executive over
LCM (from the config or by the authenticated KIND_INJECT_FAULT), and its expected safe outcome,
measured in simulated time from the executive's own messages (RCC_SAFETY_EVENT) and SIM_TRUTH.

Times: `onset` is the fault's start_s on the world's clock; a "stop" is the last SIM_TRUTH instant
at which a chassis moved faster than STILL_MPS. The follower is SRR2K (formation.leader = srr)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field

import numpy as np
import pytest

import rcc
from rcc_supervisor import _core, auth
from rcc_supervisor.executive_link import ExecutiveLink
from rcc_supervisor.inbox import SIGNED_TAIL_BYTES
from rcc_supervisor.faults import FaultSpecError, inject_fault, parse_fault_spec

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Result = rcc.motion_result_t
Event = rcc.safety_event_t

pytestmark = pytest.mark.integration

STILL_MPS = 0.005      # a chassis slower than 5 mm/s is at rest (as in test_lockstep.py)
FT_PERIOD_S = 0.005    # 200 Hz
T0_S = 2.0             # faults start this long after the motion starts (the rovers are rolling)


@dataclass
class Drive:
    result: rcc.motion_result_t
    start_s: float                      # the world's clock when the drive was commanded
    events: list = field(default_factory=list)
    truths: list = field(default_factory=list)
    statuses: list = field(default_factory=list)
    link: ExecutiveLink | None = None

    def event(self, rover: str | None = None):
        found = [e for e in self.events if rover is None or e.rover == rover]
        assert found, f"no safety event ({self.result.reason})"
        return found[0]

    def last_moving_s(self, rover: str | None = None) -> float:
        """The last SIM_TRUTH time at which the rover's chassis (either, if None) moved faster
        than STILL_MPS."""
        bodies = ("srr/chassis", "srr2k/chassis") if rover is None else (f"{rover}/chassis",)
        moving = [t.utime * 1e-6 for t in self.truths
                  if any(np.linalg.norm(t.linear_velocity_mps[i][:2]) > STILL_MPS
                         for i, name in enumerate(t.body_names) if name in bodies)]
        return max(moving) if moving else self.start_s


def drive(lcm_url: str, faults=(), distance_m: float = 0.3, after=None) -> Drive:
    """One formation drive (velocity control, no leader delay) of a running executive, with
    `faults` (callables world_time_s -> KIND_INJECT_FAULT fields) commanded first; `after(link,
    drive)` runs with the session still open."""
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        events, truths, statuses = [], [], []
        link.lc.subscribe("RCC_SAFETY_EVENT", lambda _c, d: events.append(Event.decode(d)))
        link.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(rcc.sim_truth_t.decode(d))).set_queue_capacity(100000)
        link.lc.subscribe("RCC_LOOP_STATUS", lambda _c, d: statuses.append(rcc.loop_status_t.decode(d)))
        link.start_heartbeat()
        link.spin(0.3)
        start_s = link.last_executive_utime * 1e-6
        for make in faults:
            inject_fault(link, make(start_s))
        exchange = link.request(Cmd.KIND_DRIVE, distance_m=distance_m, velocity_control=True, leader_delay_s=0.0)
        assert exchange.ack.accepted, exchange.ack.reason
        result = link.wait_result(exchange, 300.0)
        link.spin(0.6)
        outcome = Drive(result, start_s, events, truths, statuses, link)
        if after is not None:
            after(link, outcome)
        link.stop_heartbeat()
    return outcome


def assert_latched(link: ExecutiveLink) -> None:
    """After the stop: the executive says STOPPED and refuses a new motion until a reset."""
    assert link.last_executive_heartbeat.state == rcc.heartbeat_t.STATE_STOPPED
    refused = link.request(Cmd.KIND_DRIVE, distance_m=0.05)
    assert refused.ack.reason_code == Ack.REASON_LATCHED, refused.ack.reason


# The faulted rover's wheels stop on the tripping sample: its chassis is at rest by the next
# SIM_TRUTH (10 Hz) or the one after. It tells its partner over the link (the leader's action or
# the follower's notice, every tick, 0.02 s latency): the partner latches partner_stopped within
# two ticks of the trip (the trip inside tick k goes out at tick k + 1, is read at k + 2) and is at
# rest within TEAM_STOP_S. (Before the partner was told, it ran on 3.6-6.3 s, until the beam
# tripped its own monitor.)
FAULTED_STOP_S = 0.2
TOLD_WITHIN_S = 0.2
TEAM_STOP_S = 0.5


def assert_stops(out: Drive, rover: str, trip_s: float, told: bool = True) -> None:
    """`rover` stopped within FAULTED_STOP_S of `trip_s`, the team within TEAM_STOP_S; with `told`
    the partner stopped because `rover` said so over the link."""
    assert out.last_moving_s(rover) - trip_s <= FAULTED_STOP_S
    assert out.last_moving_s() - trip_s <= TEAM_STOP_S
    if told:
        partner = "srr" if rover == "srr2k" else "srr2k"
        event = out.event(partner)
        assert event.cause == Event.CAUSE_PARTNER_STOPPED, event.description
        assert f"{rover} stopped on a failure" in event.description
        assert 0.0 < event.utime * 1e-6 - trip_s <= TOLD_WITHIN_S + 1e-9


def report(name: str, onset_s: float, drive_: Drive, event=None) -> None:
    detected = f"detected {event.utime * 1e-6 - onset_s:.3f} s after onset; " if event is not None else ""
    print(f"{name}: {detected}srr still {drive_.last_moving_s('srr') - onset_s:.3f} s, srr2k still "
          f"{drive_.last_moving_s('srr2k') - onset_s:.3f} s after onset; "
          f"result {drive_.result.reason_code}: {drive_.result.reason}")


def test_ft_nan_stops_on_the_first_sample_and_latches(lcm_url, executives):
    # From the config: NaN on the follower's force_n.y, T0_S into the drive (world clock ~0.1 s).
    executives.start(lcm_url, ["faults.ft_nan.rover=\"srr2k\"", f"faults.ft_nan.start_s={T0_S}",
                               "faults.ft_nan.duration_s=0.1"])
    out = drive(lcm_url, after=lambda link, _d: assert_latched(link))
    event = out.event("srr2k")
    report("ft_nan", T0_S, out, event)
    assert out.result.reason_code == Result.REASON_SAFETY_STOP and "not finite" in out.result.reason
    assert event.cause == Event.CAUSE_NON_FINITE
    assert 0.0 <= event.utime * 1e-6 - T0_S <= FT_PERIOD_S + 1e-9
    assert_stops(out, "srr2k", event.utime * 1e-6)


def test_ft_stuck_commanded_stops_within_stuck_samples_and_latches(lcm_url, executives):
    executives.start(lcm_url)
    fault = lambda now: {"fault": "ft_stuck", "rover": "srr", "fault_start_s": now + T0_S,
                         "fault_duration_s": 10.0}
    out = drive(lcm_url, faults=[fault], after=lambda link, _d: assert_latched(link))
    onset = out.start_s + T0_S
    event = out.event("srr")
    report("ft_stuck", onset, out, event)
    assert event.cause == Event.CAUSE_STUCK and "stuck" in out.result.reason
    # 20 identical samples: the first frozen one plus 19 copies.
    assert 0.0 < event.utime * 1e-6 - onset <= 20 * FT_PERIOD_S + 1e-9
    assert_stops(out, "srr", event.utime * 1e-6)


def test_ft_spike_burst_stops_within_the_sustain_window(lcm_url, executives):
    executives.start(lcm_url, ["faults.ft_spike_force_y.rover=\"srr2k\"",
                               f"faults.ft_spike_force_y.start_s={T0_S}", "faults.ft_spike_force_y.duration_s=0.1",
                               "faults.ft_spike_force_y.force_y_n=100.0"])
    out = drive(lcm_url, after=lambda link, _d: assert_latched(link))
    event = out.event("srr2k")
    report("ft_spike_force_y burst", T0_S, out, event)
    assert event.cause == Event.CAUSE_FORCE_Y and abs(event.value) > 44.6
    assert 0.0 < event.utime * 1e-6 - T0_S <= 10 * FT_PERIOD_S + 1e-9   # sustain_samples = 10
    assert_stops(out, "srr2k", event.utime * 1e-6)


def test_ft_single_sample_spike_is_ridden_through(lcm_url, executives):
    # One sample of +100 N·m: a contact spike, shorter than the sustain window: no stop.
    executives.start(lcm_url)
    fault = lambda now: {"fault": "ft_spike_torque_z", "rover": "srr2k", "fault_start_s": now + T0_S,
                         "fault_duration_s": FT_PERIOD_S, "fault_magnitude": 100.0}
    out = drive(lcm_url, faults=[fault], distance_m=0.1)
    report("ft_spike_torque_z one sample", out.start_s + T0_S, out)
    assert out.result.reason_code == Result.REASON_NONE, out.result.reason
    assert not out.events
    assert out.result.srr2k_achieved_m == pytest.approx(0.1, abs=0.01)


def test_ft_drift_stops_when_it_crosses_the_threshold(lcm_url, executives):
    rate = 20.0  # N/s on the follower's F_Y
    executives.start(lcm_url, ["faults.ft_drift_force_y.rover=\"srr2k\"", "faults.ft_drift_force_y.start_s=1.0",
                               "faults.ft_drift_force_y.duration_s=30.0",
                               f"faults.ft_drift_force_y.force_y_rate_n_per_s={rate}"])
    out = drive(lcm_url)
    event = out.event("srr2k")
    report("ft_drift_force_y 20 N/s", 1.0, out, event)
    assert event.cause == Event.CAUSE_FORCE_Y and abs(event.value) > 44.6
    # The drift alone reaches 44.6 N after 2.23 s; the beam's own F_Y (a few N) shifts it.
    assert 1.5 < event.utime * 1e-6 - 1.0 < 3.0
    assert_stops(out, "srr2k", event.utime * 1e-6)


def test_ft_dropout_stops_as_a_stale_sensor(lcm_url, executives):
    executives.start(lcm_url, ["faults.ft_dropout.rover=\"srr\"", f"faults.ft_dropout.start_s={T0_S}",
                               "faults.ft_dropout.duration_s=1.0"])
    out = drive(lcm_url, after=lambda link, _d: assert_latched(link))
    event = out.event("srr")
    report("ft_dropout", T0_S, out, event)
    assert event.cause == Event.CAUSE_STALE and "stale" in out.result.reason
    assert 0.0 < event.utime * 1e-6 - T0_S <= 10 * FT_PERIOD_S + 1e-9
    assert_stops(out, "srr", event.utime * 1e-6)


def test_link_outage_stops_both_rovers_after_the_silence_timeout(lcm_url, executives):
    executives.start(lcm_url, [f"faults.link_outage.start_s={T0_S}", "faults.link_outage.duration_s=5.0"])
    out = drive(lcm_url, after=lambda link, _d: assert_latched(link))
    follower, leader = out.event("srr2k"), out.event("srr")
    report("link_outage", T0_S, out, follower)
    # The radio is down both ways: each rover hears nothing from the other and stops on its own.
    assert follower.cause == leader.cause == Event.CAUSE_LINK_SILENT
    assert "link to the leader silent" in follower.description
    assert "link to the follower silent" in leader.description
    assert "silent" in out.result.reason
    for event in (follower, leader):
        # The newest message was sent at most one tick before onset; silence_timeout_s = 1.0 s.
        assert 0.9 <= event.utime * 1e-6 - T0_S <= 1.1 + 1e-9, event.description
        assert_stops(out, event.rover, event.utime * 1e-6, told=False)


def test_link_loss_burst_is_ridden_through_and_repeatable(lcm_url, executives):
    # Half the messages lost over 3 s: the follower keeps its last action (formation held).
    executives.start(lcm_url, ["faults.link_loss.start_s=1.0", "faults.link_loss.duration_s=3.0",
                               "faults.link_loss.loss_probability=0.5"])

    out = drive(lcm_url, distance_m=0.1)
    lost = max(s.link_lost for s in out.statuses)
    report(f"link_loss p=0.5 ({lost} lost)", 1.0, out)
    assert out.result.reason_code == Result.REASON_NONE, out.result.reason
    assert lost >= 5 and not out.events
    assert out.result.srr2k_achieved_m == pytest.approx(0.1, abs=0.01)


def test_link_loss_draws_are_repeatable_after_a_reset(lcm_url, executives):
    executives.start(lcm_url, ["faults.link_loss.start_s=0.5", "faults.link_loss.duration_s=2.0",
                               "faults.link_loss.loss_probability=0.5"])
    runs = []
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        truths = []
        # The world's content: the signed tail (wall_utime, mac) differs with the time it was sent.
        link.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(d[:-SIGNED_TAIL_BYTES])).set_queue_capacity(100000)
        link.start_heartbeat()
        for _ in range(2):
            link.wait_result(link.request(Cmd.KIND_RESET_WORLD, world_seed=11), 60.0)
            truths.clear()
            exchange = link.request(Cmd.KIND_DRIVE, distance_m=0.05, velocity_control=True, leader_delay_s=0.0)
            runs.append((link.wait_result(exchange, 300.0), list(truths)))
            link.spin(0.3)
            runs[-1] = (runs[-1][0], list(truths))
        link.stop_heartbeat()
    (first, truth_a), (second, truth_b) = runs
    assert first.reason_code == second.reason_code == Result.REASON_NONE
    assert first.srr2k_achieved_m == second.srr2k_achieved_m
    assert len(truth_a) == len(truth_b) > 10 and truth_a == truth_b


def test_wheel_slip_burst_on_the_follower_is_held_by_formation_control_or_stopped(lcm_url, executives):
    burst_s = 2.0
    executives.start(lcm_url, ["faults.wheel_slip.rover=\"srr2k\"", f"faults.wheel_slip.start_s={T0_S}",
                               f"faults.wheel_slip.duration_s={burst_s}", "faults.wheel_slip.traction_scale=0.1"])
    out = drive(lcm_url, distance_m=0.3)
    report("wheel_slip srr2k x0.1 for 2 s", T0_S, out, out.events[0] if out.events else None)
    if out.result.reason_code == Result.REASON_SAFETY_STOP:
        assert_stops(out, out.events[0].rover, out.events[0].utime * 1e-6)
    else:
        assert out.result.reason_code == Result.REASON_NONE, out.result.reason
        # The leader (no slip) drove the distance; the slipping follower's odometry counts its
        # wheels' spin, which the slip makes longer than its ground travel, never shorter. Its
        # law, seeing it fall behind, speeds it up by at most ΔV_MAX per action tick from V_B
        # (the executive's defaults: 0.5 cm/s per 0.1 s tick from 2.4 cm/s), so over the 2 s
        # burst (20 ticks) the wheels roll at most Σ (V_B + ΔV_MAX·k)·tick = 15.3 cm, spun or not
        # (measured: 0.41 m in all).
        assert out.result.srr_achieved_m == pytest.approx(0.3, abs=0.03)
        defaults = _core.RccConfig()
        tick_s = 1.0 / defaults.timing.action_rate_hz
        v_b_mps, dv_max_mps = defaults.control.drive.base_speed_cmps / 100, defaults.control.drive.max_step_cmps / 100
        most_spin_m = sum((v_b_mps + dv_max_mps * k) * tick_s for k in range(1, round(burst_s / tick_s) + 1))
        assert 0.27 <= out.result.srr2k_achieved_m <= 0.3 + 0.03 + most_spin_m


def observe(link: ExecutiveLink, rover: str) -> tuple[rcc.motion_result_t, list]:
    seen = []
    channel = "RCC_OBSERVATION_" + rover.upper()
    subscription = link.lc.subscribe(channel, lambda _c, d: seen.append(rcc.fiducial_observation_t.decode(d)))
    exchange = link.request(Cmd.KIND_OBSERVE, rover=rover, observe_repeats=2)
    result = link.wait_result(exchange, 60.0)
    link.spin(0.2)
    link.lc.unsubscribe(subscription)
    return result, seen


def test_vision_glare_and_a_wrong_baseline_are_rejected_with_a_reason(lcm_url, executives):
    # The team 3 m from the structure, which both cameras see (test_executive_observe.py).
    executives.start(lcm_url, ["world.start_x_m=3.0"])
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        link.spin(0.3)
        now = link.last_executive_utime * 1e-6
        clean, _ = observe(link, "srr")
        assert clean.reason_code == Result.REASON_NONE, clean.reason
        inject_fault(link, {"fault": "vision_glare", "rover": "srr", "fault_start_s": now,
                            "fault_duration_s": 100.0, "fault_magnitude": 250.0})
        glare, _ = observe(link, "srr")
        other, _ = observe(link, "srr2k")
        inject_fault(link, {"fault": "camera_baseline", "rover": "srr2k", "fault_start_s": now,
                            "fault_duration_s": 100.0, "fault_magnitude": 0.03})
        baseline, _ = observe(link, "srr2k")
        link.stop_heartbeat()
    print(f"vision_glare: {glare.reason}\ncamera_baseline: {baseline.reason}")
    assert glare.reason_code == Result.REASON_NOT_VISIBLE and "satur" in glare.reason
    assert other.reason_code == Result.REASON_NONE, other.reason  # the other rover's camera is fine
    assert baseline.reason_code == Result.REASON_NOT_VISIBLE, baseline.reason


def test_camera_yaw_error_is_not_detectable_by_one_observation(lcm_url, executives):
    # A camera turned 0.05 rad off its calibration still gives a valid fiducial fit, displaced
    # sideways by about range x yaw error: no single observation can tell (docs/faults.md).
    executives.start(lcm_url, ["world.start_x_m=3.0"])
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        link.spin(0.3)
        now = link.last_executive_utime * 1e-6
        _, clean = observe(link, "srr")
        inject_fault(link, {"fault": "camera_yaw", "rover": "srr", "fault_start_s": now,
                            "fault_duration_s": 100.0, "fault_magnitude": 0.05})
        result, yawed = observe(link, "srr")
        link.stop_heartbeat()
    assert result.reason_code == Result.REASON_NONE, result.reason
    shift_m = yawed[-1].lateral_y_m - clean[-1].lateral_y_m
    turn = yawed[-1].heading_rad - clean[-1].heading_rad
    expected_m = clean[-1].range_x_m * 0.05
    print(f"camera_yaw 0.05 rad: observation valid, lateral shift {shift_m * 1000:+.1f} mm "
          f"(range x error = {expected_m * 1000:.1f} mm), heading {turn:+.4f} rad")
    assert 0.5 * expected_m < abs(shift_m) < 1.5 * expected_m


def _mission_with_a_yawed_camera(lcm_url, tmp_path, yaw_error_rad):
    done = subprocess.run(
        [sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", lcm_url, "--images", "none",
         "--runs-dir", str(tmp_path), "--fault",
         f"camera_yaw:rover=srr,start_s=1.0,duration_s=100000,yaw_error_rad={yaw_error_rad}"],
        capture_output=True, text=True, timeout=600)
    (run_dir,) = list(tmp_path.iterdir())
    summary = json.loads((run_dir / "summary.json").read_text())
    print(f"camera_yaw {yaw_error_rad} rad, mission: {summary['outcome']}: {summary['reason']}; "
          f"truth error at the grasp points {summary.get('alignment_error_m')}")
    assert "camera_yaw" in summary["faults"][0]
    return done, summary


@pytest.mark.slow
def test_a_mission_with_a_camera_yawed_by_0_01_rad_still_places_its_beam_within_a_centimetre(lcm_url, tmp_path):
    # At phase 1's end the cameras see the structure ~1.9 m away: SRR's view is off by ~1.9 m x
    # 0.01 = 19 mm against SRR2K's, a crab of the average leaves each rover ~10 mm, phase 1's
    # 2 cm tolerance (docs/alignment.md) lets the team on, and at phase 2's 0.12 m
    # standoff the same yaw costs ~1.2 mm: the beam is placed, within 1 cm by truth. (0.02 rad
    # is at the edge of the 2 cm: it placed at seed 7 before the furrows, with 19.8 mm left, and
    # places in 3 of 8 seeds on the furrowed pit; docs/faults.md.)
    done, summary = _mission_with_a_yawed_camera(lcm_url, tmp_path, 0.01)
    assert done.returncode == 0, done.stdout[-2000:]
    assert summary["outcome"] == "success", summary["reason"]
    assert max(summary["alignment_error_m"].values()) < 0.01


@pytest.mark.slow
def test_a_mission_with_a_camera_yawed_by_0_05_rad_degrades_to_an_alignment_failure_and_places_nothing(
        lcm_url, tmp_path):
    # One observation cannot tell (above); the mission can: at the storage SRR's Eq. 2 angle to
    # the beam reads 2.9 deg more than SRR2K's, more than an approach in formation leaves
    # (alignment.max_heading_difference_rad), and the storage alignment fails, naming the
    # disagreement, before any beam is gripped (squared up each to its own view, the rovers
    # would grip it with their chassis 2.9 deg apart; the same mission without the fault places
    # its beam: tests/python/test_mission.py).
    done, summary = _mission_with_a_yawed_camera(lcm_url, tmp_path, 0.05)
    assert done.returncode != 0, done.stdout[-2000:]
    assert summary["outcome"] == "alignment_failure", summary["reason"]
    assert summary["reason"].startswith("storage: heading disagreement"), summary["reason"]
    assert "srr" in summary["reason"] and "srr2k" in summary["reason"]
    assert not summary["seated_by_truth"]


def test_fault_commands_are_checked_and_authenticated(lcm_url, executives):
    executives.start(lcm_url)
    with ExecutiveLink(lcm_url, heartbeat_period_s=0.1) as link:
        link.start_heartbeat()
        link.spin(0.3)
        now = link.last_executive_utime * 1e-6
        cases = [
            ({"fault": "ft_nan_typo", "rover": "srr", "fault_start_s": now + 1, "fault_duration_s": 1.0},
             Ack.REASON_UNKNOWN_FAULT, "is not a fault; accepted: ft_stuck"),
            ({"fault": "wheel_slip", "rover": "srr", "fault_start_s": now + 1, "fault_duration_s": 1.0,
              "fault_magnitude": 2.0}, Ack.REASON_OUT_OF_RANGE, "traction_scale) = 2 is out of range"),
            ({"fault": "ft_nan", "rover": "srr3k", "fault_start_s": now + 1, "fault_duration_s": 1.0},
             Ack.REASON_UNKNOWN_ROVER, "srr3k"),
            ({"fault": "ft_nan", "rover": "srr", "fault_start_s": now + 1, "fault_duration_s": 0.0},
             Ack.REASON_OUT_OF_RANGE, "fault_duration_s = 0"),
            ({"fault": "ft_nan", "rover": "srr", "fault_start_s": now + 1, "fault_duration_s": float("nan")},
             Ack.REASON_NON_FINITE, "fault_duration_s = nan"),
            ({"fault": "link_outage", "rover": "srr", "fault_start_s": now + 1, "fault_duration_s": 1.0},
             Ack.REASON_OUT_OF_RANGE, "not per rover"),
        ]
        for fields, code, text in cases:
            exchange = link.request(Cmd.KIND_INJECT_FAULT, **fields)
            assert exchange.ack.reason_code == code and text in exchange.ack.reason, exchange.ack.reason
        drive_ = link.request(Cmd.KIND_DRIVE, distance_m=0.01, leader_delay_s=0.0)
        link.wait_result(drive_, 120.0)
        past = link.request(Cmd.KIND_INJECT_FAULT, fault="ft_nan", rover="srr", fault_start_s=0.0,
                            fault_duration_s=1.0)
        assert past.ack.reason_code == Ack.REASON_OUT_OF_RANGE and "the world's clock now" in past.ack.reason
        # A forged fault (wrong key) is refused and schedules nothing: the next drive completes.
        forged = link.make_command(Cmd.KIND_INJECT_FAULT, fault="ft_nan", rover="srr",
                                   fault_start_s=link.last_executive_utime * 1e-6, fault_duration_s=100.0)
        acks = []
        link.lc.subscribe("RCC_COMMAND_ACK", lambda _c, d: acks.append(Ack.decode(d)))
        link.publish_raw("RCC_COMMAND", auth.sign(forged, bytes(32), wall_utime=time.time_ns() // 1000))
        link.spin(0.3)
        assert any(a.reason_code == Ack.REASON_UNAUTHENTICATED for a in acks)
        fine = link.request(Cmd.KIND_DRIVE, distance_m=0.02, leader_delay_s=0.0)
        assert link.wait_result(fine, 120.0).reason_code == Result.REASON_NONE
        link.stop_heartbeat()


def test_parse_fault_spec_names_what_is_wrong() -> None:
    assert parse_fault_spec("ft_spike_force_y:rover=srr2k,start_s=3,duration_s=0.1,force_y_n=80") == {
        "fault": "ft_spike_force_y", "rover": "srr2k", "fault_start_s": 3.0, "fault_duration_s": 0.1,
        "fault_magnitude": 80.0}
    assert parse_fault_spec("executive_abort:start_s=5") == {"fault": "executive_abort", "rover": "",
                                                             "fault_start_s": 5.0}
    for bad, text in [("ft_nann:start_s=1", "is not a fault"), ("ft_nan:start_s=1", "duration_s is required"),
                      ("link_outage:rover=srr,duration_s=1", "is not key=value with a key of"),
                      ("ft_nan:duration_s=x", "is not a number"), ("ft_nan:duration_s=inf", "is not finite")]:
        with pytest.raises(FaultSpecError, match=text):
            parse_fault_spec(bad)


@pytest.mark.serial
@pytest.mark.parametrize("insecure", [False, True], ids=["signed", "insecure-no-auth"])
def test_executive_abort_is_reported_as_executive_lost_within_1_s(lcm_url, tmp_path, insecure):
    # Also with `rcc run --insecure-no-auth`: passed to the executive, both warn, the (unsigned)
    # fault command is taken by the keyless executive.
    lines: list[tuple[float, str]] = []
    process = subprocess.Popen(
        [sys.executable, "-m", "rcc_supervisor.cli", "run", "--lcm-url", lcm_url, "--images", "none",
         "--runs-dir", str(tmp_path), "--fault", "executive_abort:start_s=1.0"]
        + (["--insecure-no-auth"] if insecure else []),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    reader = threading.Thread(target=lambda: [lines.append((time.monotonic(), l.rstrip())) for l in process.stdout],
                              daemon=True)
    reader.start()
    try:
        code = process.wait(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        reader.join(timeout=5)
        process.stdout.close()
    text = "\n".join(l for _, l in lines)
    aborted = [at for at, l in lines if "injected fault executive_abort" in l]
    lost = [at for at, l in lines if "executive lost" in l]
    assert aborted and lost, text
    print(f"executive_abort: 'executive lost' {lost[0] - aborted[0]:.3f} s after the abort")
    assert lost[0] - aborted[0] < 1.0
    assert code == 1
    assert ("WARNING: insecure" in text) == insecure, text
    (run_dir,) = list(tmp_path.iterdir())
    summary = json.loads((run_dir / "summary.json").read_text())
    assert "executive lost" in summary["reason"] and summary["outcome"] != "success"
    assert summary["executive_exit_code"] == -signal.SIGABRT
    assert "executive_abort" in summary["faults"][0]
