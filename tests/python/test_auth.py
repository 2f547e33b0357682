"""Authentication of commands and supervisor heartbeats, tried as an attacker on the LCM group
would: forged messages under the owner's session id (no key, a wrong key, tampered bytes) and
replayed ones are all rejected, counted, and change nothing; a killed supervisor's rovers stop
within the watchdog time although forged heartbeats keep coming (executive_node.h, auth.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import lcm
import pytest

import rcc
from rcc_supervisor import auth, processes
from rcc_supervisor.executive_link import ExecutiveLink

Ack = rcc.command_ack_t
Cmd = rcc.command_t
Result = rcc.motion_result_t

pytestmark = pytest.mark.integration

WRONG_KEY = bytes(range(32))


def now_utime() -> int:
    return time.time_ns() // 1000


def forged_command(session_id: int, seq: int, kind: int, key: bytes | None, **fields) -> bytes:
    command = Cmd()
    command.session_id, command.seq, command.kind = session_id, seq, kind
    command.leader_delay_s = -1.0
    for name, value in fields.items():
        setattr(command, name, value)
    return auth.sign(command, key, wall_utime=now_utime())


def forged_heartbeat(session_id: int, count: int, key: bytes | None, utime: int) -> bytes:
    beat = rcc.heartbeat_t()
    beat.utime, beat.wall_utime, beat.sender = utime, now_utime(), "rcc-supervisor"
    beat.session_id, beat.count = session_id, count
    return auth.sign(beat, key)


class Listener:
    """Raw LCM: what the executive answers, whoever asked."""

    def __init__(self, url: str):
        self.lc = lcm.LCM(url)
        self.acks: list[rcc.command_ack_t] = []
        self.results: list[tuple[float, rcc.motion_result_t]] = []
        self.status: rcc.loop_status_t | None = None
        self.supervisor_beats: list[bytes] = []
        self.lc.subscribe("RCC_COMMAND_ACK", lambda _c, d: self.acks.append(Ack.decode(d)))
        self.lc.subscribe("RCC_MOTION_RESULT",
                          lambda _c, d: self.results.append((time.monotonic(), Result.decode(d))))
        self.lc.subscribe("RCC_LOOP_STATUS", self._on_status)
        self.lc.subscribe("RCC_HEARTBEAT_SUPERVISOR", lambda _c, d: self.supervisor_beats.append(d))

    def _on_status(self, _c, data):
        self.status = rcc.loop_status_t.decode(data)

    def spin(self, seconds: float) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.lc.handle_timeout(20)

    def fresh_status(self) -> rcc.loop_status_t:
        """A loop status published after this call (4 Hz)."""
        self.status = None
        deadline = time.monotonic() + 5.0
        while self.status is None and time.monotonic() < deadline:
            self.lc.handle_timeout(50)
        assert self.status is not None, "no RCC_LOOP_STATUS"
        return self.status


def test_forged_commands_and_heartbeats_are_all_rejected_and_change_nothing(link):
    link.start_heartbeat()
    claim = link.request(Cmd.KIND_SET_ROLES, leader="srr")
    assert link.wait_result(claim, 5.0).status == Result.STATUS_DONE
    listener = Listener(link.lcm_url)
    before = listener.fresh_status()
    session = link.session_id
    forged = []
    for key in (None, WRONG_KEY):
        forged += [
            forged_command(session, 2**62, Cmd.KIND_DRIVE, key, distance_m=0.1),
            forged_command(session, 2, Cmd.KIND_DRIVE, key, distance_m=0.1),
            forged_command(session, 2, Cmd.KIND_STOP, key),
            forged_command(session, 2, Cmd.KIND_RESET_WORLD, key, world_seed=3),
            forged_command(session, 2, Cmd.KIND_SET_ROLES, key, leader="srr2k"),
        ]
    # Tampered: the owner's key signed a 1 cm drive; the attacker makes it 1 m, mac kept.
    genuine = Cmd()
    genuine.session_id, genuine.seq, genuine.kind, genuine.distance_m = session, 2, Cmd.KIND_DRIVE, 0.01
    signed = auth.sign(genuine, link.key, wall_utime=now_utime())
    genuine.distance_m = 1.0
    forged.append(genuine.encode()[:-32] + signed[-32:])
    for data in forged:
        link.publish_raw("RCC_COMMAND", data)
    beats = [forged_heartbeat(session, 10**9 + i, key, utime=10**12) for i in range(5)
             for key in (None, WRONG_KEY)]
    for data in beats:
        link.publish_raw("RCC_HEARTBEAT_SUPERVISOR", data)
    listener.spin(0.5)
    rejected = [a for a in listener.acks if a.reason_code == Ack.REASON_UNAUTHENTICATED]
    assert len(rejected) == len(forged) == 11
    assert all(not a.accepted and a.session_id == 0 and a.seq == 0 for a in rejected)
    assert any("missing" in a.reason for a in rejected) and any("wrong" in a.reason for a in rejected)
    assert [a for a in listener.acks if a.accepted] == []
    assert listener.results == [], "a forged command was executed"
    after = listener.fresh_status()
    assert after.auth_rejected - before.auth_rejected == len(forged) + len(beats)
    assert after.physics_steps == before.physics_steps, "the world moved"
    assert after.lockstep_waits == before.lockstep_waits
    # The owner's sequence did not advance (2^62 was not taken) and it still owns the executive.
    assert link.counters.unmatched_acks == 0 and link.counters.duplicate_acks == 0
    follow = link.request(Cmd.KIND_SET_ROLES, leader="srr2k")
    assert follow.command.seq == 2 and follow.ack.accepted, follow.ack.reason
    assert link.wait_result(follow, 5.0).status == Result.STATUS_DONE


def test_replayed_commands_and_heartbeats_change_nothing(executives, lcm_url):
    executives.start(lcm_url, ["executive.auth_window_s=0.5"])
    listener = Listener(lcm_url)
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        first = link.request(Cmd.KIND_SET_ROLES, leader="srr2k")
        link.wait_result(first, 5.0)
        last = link.request(Cmd.KIND_SET_ROLES, leader="srr")
        link.wait_result(last, 5.0)
        listener.spin(0.3)
        captured_beat = listener.supervisor_beats[-1]
        before = listener.fresh_status()
        results_before = len(listener.results)
        # An older command again, inside the window (signed afresh, so that a slow, loaded
        # machine cannot push it past the 0.5 s window): stale, changes nothing.
        listener.acks.clear()
        link.publish_raw("RCC_COMMAND", auth.sign(first.command, link.key, wall_utime=now_utime()))
        listener.spin(0.3)
        (stale,) = listener.acks
        assert not stale.accepted and stale.reason_code == Ack.REASON_STALE_SEQ, stale.reason
        # The owner's next command, recorded while signed and delivered 0.7 s late: expired.
        delayed = link.make_command(Cmd.KIND_SET_ROLES, leader="srr2k")
        late = auth.sign(delayed, link.key, wall_utime=now_utime() - 700_000)
        # A heartbeat replayed verbatim, and one signed 0.7 s ago with a higher count.
        old_beat = rcc.heartbeat_t.decode(captured_beat)
        old_beat.count += 10**6
        old_beat.wall_utime -= 700_000
        listener.acks.clear()
        link.publish_raw("RCC_COMMAND", late)
        link.publish_raw("RCC_HEARTBEAT_SUPERVISOR", captured_beat)
        link.publish_raw("RCC_HEARTBEAT_SUPERVISOR", auth.sign(old_beat, link.key))
        listener.spin(0.3)
        (expired,) = listener.acks
        assert not expired.accepted and expired.reason_code == Ack.REASON_EXPIRED
        assert expired.session_id == 0 and "auth_window_s" in expired.reason, expired.reason
        after = listener.fresh_status()
        assert after.replay_rejected - before.replay_rejected == 3  # the command and two beats
        assert after.auth_rejected == before.auth_rejected
        assert len(listener.results) == results_before, "a replay was executed"
        # The delayed seq was not consumed: the same seq, sent now, is accepted and executed.
        retry = link.send(delayed)
        assert link.wait_ack(retry, 2.0).accepted
        assert link.wait_result(retry, 5.0).status == Result.STATUS_DONE
        link.stop_heartbeat()


SUPERVISOR = """
import sys, time, rcc
from rcc_supervisor.executive_link import ExecutiveLink
link = ExecutiveLink(sys.argv[1])
link.start_heartbeat()
exchange = link.request(rcc.command_t.KIND_DRIVE, distance_m=5.0, velocity_control=True)
print(link.session_id if exchange.ack.accepted else exchange.ack.reason, flush=True)
while True:
    link.spin(1.0)  # echoes the executive's heartbeats (the --fast lockstep)
"""


@pytest.mark.serial
@pytest.mark.parametrize("mode", ["realtime", "fast"])
def test_killed_supervisor_stops_the_rovers_while_forged_heartbeats_keep_coming(
        executives, lcm_url, tmp_path, mode):
    executives.start(lcm_url, extra=["--realtime"] if mode == "realtime" else [])
    script = tmp_path / "supervisor.py"
    script.write_text(textwrap.dedent(SUPERVISOR))
    listener = Listener(lcm_url)
    truths = []
    listener.lc.subscribe("SIM_TRUTH", lambda _c, d: truths.append(
        (time.monotonic(), rcc.sim_truth_t.decode(d)))).set_queue_capacity(100000)
    supervisor = subprocess.Popen([sys.executable, str(script), lcm_url], stdout=subprocess.PIPE, text=True)
    stop_forging = threading.Event()
    try:
        session = int(supervisor.stdout.readline().strip())
        listener.spin(0.5)  # the drive runs; real heartbeats are captured
        captured = list(listener.supervisor_beats[-5:])
        assert captured, "no supervisor heartbeat seen"
        before = listener.fresh_status()

        def forge():  # 30 forged heartbeats a second, each kind in turn, from before the kill on
            forger = lcm.LCM(lcm_url)
            count = 10**9
            while not stop_forging.is_set():
                count += 1
                forger.publish("RCC_HEARTBEAT_SUPERVISOR",
                               forged_heartbeat(session, count, None, utime=10**12))
                forger.publish("RCC_HEARTBEAT_SUPERVISOR",
                               forged_heartbeat(session, count, WRONG_KEY, utime=10**12))
                forger.publish("RCC_HEARTBEAT_SUPERVISOR", captured[count % len(captured)])
                stop_forging.wait(0.1)

        forger = threading.Thread(target=forge, daemon=True)
        forger.start()
        listener.spin(0.2)
        assert listener.results == [], "the drive ended before the kill"
        killed_at = time.monotonic()
        supervisor.send_signal(signal.SIGKILL)
        supervisor.wait()
        deadline = time.monotonic() + 10.0
        while not listener.results and time.monotonic() < deadline:
            listener.lc.handle_timeout(20)
        listener.spin(0.5)  # forged heartbeats continue after the stop: nothing resumes
        after = listener.fresh_status()
    finally:
        stop_forging.set()
        supervisor.kill()
        supervisor.stdout.close()
    assert len(listener.results) == 1, [r.reason for _, r in listener.results]
    arrived_at, result = listener.results[0]
    assert result.status == Result.STATUS_FAILED
    assert result.reason_code == Result.REASON_WATCHDOG, result.reason
    latency_s = arrived_at - killed_at
    # When both chassis came to rest (|v_xy| < 5 mm/s, simulation truth), wall s after the kill.
    def at_rest(truth):
        return all(max(abs(v) for v in truth.linear_velocity_mps[truth.body_names.index(body)][:2]) < 0.005
                   for body in ("srr/chassis", "srr2k/chassis"))
    rest_s = next((at - killed_at for at, truth in truths if at > killed_at and at_rest(truth)), None)
    print(f"{mode}: both rovers at rest {rest_s} s, result {latency_s:.3f} s after the kill")
    if mode == "realtime":
        # Wall watchdog 0.3 s from the last real heartbeat (<= 0.1 s before the kill), then the
        # next action tick (0.1 s) commands zero; the result follows a 0.5 s settle.
        assert rest_s is not None and rest_s < 0.3 + 0.1 + 0.2, rest_s
        assert latency_s < 0.3 + 0.1 + 0.5 + 0.3, latency_s
    else:
        # --fast: the world waits frozen (no motion in simulated time) and the supervisor is
        # declared dead after executive.liveness_timeout_s (5 s wall).
        assert "declared dead" in result.reason
        assert latency_s < 5.0 + 1.5, latency_s
    assert after.auth_rejected - before.auth_rejected > 0
    assert after.replay_rejected - before.replay_rejected > 0
    last = truths[-1][1]
    for body in ("srr/chassis", "srr2k/chassis"):
        velocity = last.linear_velocity_mps[last.body_names.index(body)]
        assert max(abs(v) for v in velocity[:2]) < 0.005, f"{body} still moving: {velocity}"


def test_open_stop_takes_a_stop_without_the_key_and_claims_nothing(executives, lcm_url):
    executives.start(lcm_url, ["executive.open_stop=true"])
    listener = Listener(lcm_url)
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        drive = link.request(Cmd.KIND_DRIVE, distance_m=5.0, velocity_control=True)
        assert drive.ack.accepted
        link.publish_raw("RCC_COMMAND", forged_command(link.session_id, 2**62, Cmd.KIND_STOP, None))
        assert link.wait_result(drive, 30.0).status == Result.STATUS_STOPPED
        # Its (signed) ack answers session 0, seq 0: it cannot pass for an answer to the owner.
        listener.spin(0.2)
        stops = [a for a in listener.acks if a.kind == Cmd.KIND_STOP]
        assert stops and all(a.accepted and a.session_id == 0 and a.seq == 0 for a in stops)
        # ... but a keyless drive is still refused, and the owner's seq did not jump to 2^62.
        link.publish_raw("RCC_COMMAND", forged_command(link.session_id, 2**62 + 1, Cmd.KIND_DRIVE, None,
                                                       distance_m=0.1))
        listener.spin(0.3)
        assert any(a.reason_code == Ack.REASON_UNAUTHENTICATED for a in listener.acks)
        follow = link.request(Cmd.KIND_SET_ROLES, leader="srr")
        assert follow.command.seq == 2 and follow.ack.accepted, follow.ack.reason
        link.stop_heartbeat()


def test_the_executive_refuses_to_start_without_a_usable_key(tmp_path):
    missing = tmp_path / "none.key"
    done = subprocess.run([processes.find_executive(), "--key-file", str(missing)],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2 and "rcc keygen" in done.stderr and "--insecure-no-auth" in done.stderr
    open_key, _ = auth.keygen(tmp_path / "open.key")
    os.chmod(open_key, 0o644)
    done = subprocess.run([processes.find_executive(), "--key-file", str(open_key)],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2 and "mode 644" in done.stderr and "chmod 600" in done.stderr
    with pytest.raises(auth.KeyFileError, match="chmod 600"):
        auth.load_key(open_key)


def test_a_key_in_a_directory_others_can_write_is_refused_by_both_sides(tmp_path):
    # As ssh: a 0600 key in a 0777 directory can be replaced by anyone; say which path and the fix.
    folder = tmp_path / "shared"
    folder.mkdir()
    key, _ = auth.keygen(folder / "rcc.key")
    os.chmod(folder, 0o777)
    done = subprocess.run([processes.find_executive(), "--key-file", str(key)],
                          capture_output=True, text=True, timeout=30)
    assert done.returncode == 2, done.stderr
    assert f"directory {folder} of mode 777" in done.stderr and f"chmod go-w {folder}" in done.stderr
    with pytest.raises(auth.KeyFileError, match=f"chmod go-w {folder}"):
        auth.load_key(key)
    os.chmod(folder, 0o755)  # writable by its owner alone: taken
    assert auth.load_key(key) == bytes.fromhex(key.read_text().strip())


def test_keygen_writes_a_private_key_and_keeps_an_existing_one(tmp_path):
    path, created = auth.keygen(tmp_path / "sub" / "rcc.key")
    assert created and (path.stat().st_mode & 0o777) == 0o600
    key = auth.load_key(path)
    assert len(key) == 32
    assert auth.keygen(path) == (path, False) and auth.load_key(path) == key
    message = rcc.heartbeat_t()
    encoded = auth.sign(message, key)
    assert auth.verify(encoded, key) and not auth.verify(encoded, WRONG_KEY)
    assert not auth.verify(auth.sign(message, None), key)


def test_insecure_mode_needs_its_flag_and_warns(executives, lcm_url):
    running = executives.start(lcm_url, extra=["--insecure-no-auth"])
    with ExecutiveLink(lcm_url, insecure_no_auth=True) as link:
        assert link.request(Cmd.KIND_SET_ROLES, leader="srr").ack.accepted
    running.stop()
    log = (executives.tmp_path / "executive-0.log").read_text()
    assert "WARNING: --insecure-no-auth" in log


def test_string_length_fields_below_one_are_malformed_not_a_crash(link):
    # lcm-gen's decoder, unpatched, throws on length 0 and over-reads 2 GB on INT32_MIN
    # (cmake/RccLcmPatch.cmake; found by tests/fuzz/fuzz_command_admission).
    listener = Listener(link.lcm_url)
    good = forged_command(link.session_id, 1, Cmd.KIND_PING, link.key)
    offset = 8 + 8 + 8 + 8 + 1  # fingerprint, utime, session_id, seq, kind: then rover's length
    for length in (b"\x00\x00\x00\x00", b"\x80\x00\x00\x00", b"\xff\xff\xff\xff"):
        bad = good[:offset] + length + good[offset + 4:]
        link.publish_raw("RCC_COMMAND", bad)
    listener.spin(0.3)
    assert listener.acks == []  # undecodable: counted, never answered
    assert listener.fresh_status().malformed_dropped == 3
    assert link.request(Cmd.KIND_PING).ack.accepted  # still serving


def test_safety_limits_above_the_papers_need_an_explicit_flag(tmp_path, executives, lcm_url):
    unsafe = ["--set", "safety.max_torque_z_nm=100", "--set", "executive.watchdog_timeout_s=60"]
    done = subprocess.run([processes.find_executive(), *unsafe], capture_output=True, text=True, timeout=30)
    assert done.returncode == 2
    assert "safety.max_torque_z_nm = 100 N·m is above 4 N·m (paper §3.2.2)" in done.stderr
    assert "executive.watchdog_timeout_s = 60 s is above 0.3 s" in done.stderr
    assert "--allow-unsafe-limits" in done.stderr
    running = executives.start(lcm_url, ["safety.sustain_samples=10000"], extra=["--allow-unsafe-limits"])
    running.stop()
    log = (executives.tmp_path / "executive-0.log").read_text()
    assert "WARNING: unsafe limit allowed: safety.sustain_samples = 10000 samples is above 10 samples" in log


def test_forged_acks_and_results_are_dropped_and_counted(executive, lcm_url):
    # The executive signs its acks and results; a forged one (right session and seq, wrong key),
    # sent right after the command so that it arrives before the real answer, is not taken.
    with ExecutiveLink(lcm_url) as link:
        link.start_heartbeat()
        exchange = link.send(link.make_command(rcc.command_t.KIND_DRIVE, distance_m=0.05, leader_delay_s=0.0))
        ack = rcc.command_ack_t()
        ack.session_id, ack.seq, ack.kind = link.session_id, exchange.command.seq, exchange.command.kind
        ack.accepted, ack.reason_code, ack.reason = False, rcc.command_ack_t.REASON_BUSY, "forged"
        link.publish_raw("RCC_COMMAND_ACK", auth.sign(ack, bytes(32)))
        result = rcc.motion_result_t()
        result.session_id, result.seq, result.kind = link.session_id, exchange.command.seq, exchange.command.kind
        result.reason_code, result.reason = rcc.motion_result_t.REASON_SAFETY_STOP, "forged"
        link.publish_raw("RCC_MOTION_RESULT", auth.sign(result, bytes(32)))
        link.wait_ack(exchange, 5.0)
        real = link.wait_result(exchange, 120.0)
        link.stop_heartbeat()
    assert exchange.ack.accepted and exchange.ack.reason != "forged"
    assert real.reason_code == rcc.motion_result_t.REASON_NONE and real.reason != "forged"
    assert link.counters.forged_acks >= 1 and link.counters.forged_results >= 1
