"""What a roboticist opens: a `make run` mission's log exported to MCAP (read back with the mcap
reader), written as a Rerun recording (read back with Rerun's own reader), the run folder's
top-down animation, and the log's gaps (a copy of the log with messages removed)."""

from __future__ import annotations

import collections
import json
import subprocess
import sys

import lcm
import pytest
import rerun as rr
from mcap.reader import make_reader
from PIL import Image

import rcc

pytestmark = pytest.mark.integration


def rcc_cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "rcc_supervisor.cli", *args], capture_output=True,
                          text=True, timeout=timeout)


def check_images_are_placed(mcap_path) -> None:
    """Every image's frame is reachable from "world" through /tf (a chain of parents), and each
    camera has a CameraCalibration in that frame at the image's size, with the configured focal
    length scaled by the image's downscaling."""
    from mcap_protobuf.decoder import DecoderFactory  # noqa: F401  (foxglove's schemas are protobuf)

    parents, frames, calibrations = {}, {}, {}
    with open(mcap_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        topics = ["/tf", *(f"/camera/{r}/{c}{tail}" for r in ("srr", "srr2k") for c in ("left", "right")
                           for tail in ("", "/calibration"))]
        for _schema, channel, _message, decoded in reader.iter_decoded_messages(topics=topics):
            if channel.topic == "/tf":
                parents.update({t.child_frame_id: t.parent_frame_id for t in decoded.transforms})
            elif channel.topic.startswith("/camera/") and channel.topic.endswith("/calibration"):
                calibrations[channel.topic.removesuffix("/calibration")] = decoded
            elif channel.topic.startswith("/camera/"):
                frames[channel.topic] = decoded.frame_id
    assert len(frames) == 4
    for topic, frame in frames.items():
        chain = [frame]
        while chain[-1] in parents and len(chain) < 10:
            chain.append(parents[chain[-1]])
        assert chain[-1] == "world", f"{topic}: frame {frame} reaches {chain}, not the world"
        calibration = calibrations[topic]
        assert calibration.frame_id == frame
        assert calibration.width * 4 == 1024 and calibration.K[0] * 4 == pytest.approx(760.0)  # --images downscaled (4x)
    for rover in ("srr", "srr2k"):
        # the wrist sensor on the gripper, the gripper at the end of the URDF's arm joints
        assert parents[f"{rover}/wrist_ft"] == f"{rover}/gripper"
        assert [parents[f"{rover}/{f}"] for f in ("gripper", "arm_extension", "arm_slide", "chassis")] == [
            f"{rover}/arm_extension", f"{rover}/arm_slide", f"{rover}/chassis", "world"]


def log_counts(path) -> collections.Counter:
    return collections.Counter(e.channel for e in lcm.EventLog(str(path), "r"))


@pytest.mark.slow
def test_mcap_export_holds_every_channel_with_the_logs_counts_and_foxglove_schemas(mission_run, tmp_path):
    log = mission_run / "rcc.lcmlog"
    out = tmp_path / "run.mcap"
    done = rcc_cli("log", "export", str(log), "--out", str(out))
    assert done.returncode == 0, done.stderr
    with open(out, "rb") as f:
        summary = make_reader(f).get_summary()
    topics = {c.topic: c for c in summary.channels.values()}
    counts = {summary.channels[i].topic: n for i, n in summary.statistics.channel_message_counts.items()}
    schema_of = {t: summary.schemas[c.schema_id].name for t, c in topics.items()}
    everything = log_counts(log)
    self_tests = ("RCC_SELFTEST_", "LCM_SELF_TEST")   # the processes' loop-back probes, liblcm's own
    assert any(c.startswith(self_tests) for c in everything)
    expected = {c: n for c, n in everything.items() if not c.startswith(self_tests)}
    assert "RCC_IMAGE_SRR" in expected and "SIM_TRUTH" in expected
    assert not [t for t in topics if t.startswith(self_tests)]
    assert all(name and not name.startswith("schema-") for name in schema_of.values()), schema_of
    for channel, n in expected.items():
        assert counts.get(channel) == n, channel
    assert schema_of["/scene"] == "foxglove.SceneUpdate"
    assert schema_of["/tf"] == "foxglove.FrameTransforms"
    assert schema_of["/supervisor/log"] == "foxglove.Log"
    for camera in ("/camera/srr/left", "/camera/srr/right", "/camera/srr2k/left", "/camera/srr2k/right"):
        assert schema_of[camera] == "foxglove.CompressedImage", camera
        assert counts[camera] == expected[f"RCC_IMAGE_{camera.split('/')[2].upper()}"] // 2
    assert counts["/scene"] == expected["SIM_TRUTH"]
    samples = sum(rcc.wrench_t.decode(e.data).n_samples for e in lcm.EventLog(str(log), "r")
                  if e.channel == "RCC_WRENCH_SRR2K")
    assert counts["/srr2k/wrench"] == samples
    for derived, name in (("/srr/wrench", "rcc.derived.wrench_sample"), ("/srr2k/velocity", "rcc.derived.velocity"),
                          ("/supervisor/state", "rcc.derived.supervisor_state")):
        assert schema_of[derived] == name
    check_images_are_placed(out)
    # The raw channels decode back to the LCM fields (JSON).
    with open(out, "rb") as f:
        results = [json.loads(m.data) for _s, _c, m in make_reader(f).iter_messages(topics=["RCC_MOTION_RESULT"])]
    logged = [rcc.motion_result_t.decode(e.data) for e in lcm.EventLog(str(log), "r") if e.channel == "RCC_MOTION_RESULT"]
    assert [r["seq"] for r in results] == [r.seq for r in logged]
    # The layout opens the topics the file has.
    layout = (tmp_path / "run.layout.json").read_text()
    for topic in ("/scene", "/srr/wrench", "/srr2k/velocity", "/supervisor/state", "/supervisor/log", "/camera/srr/left"):
        assert topic in layout and topic in topics, topic
    json.loads(layout)


@pytest.mark.slow
def test_rerun_recording_has_the_scene_cameras_series_and_decisions_over_the_runs_time(mission_run):
    done = rcc_cli("view", str(mission_run), "--no-viewer")
    assert done.returncode == 0, done.stderr
    rrd = mission_run / "rcc.rrd"
    rows = collections.Counter()
    times: dict[str, list] = collections.defaultdict(list)
    for chunk in rr.chunk.RrdReader(rrd).stream():
        rows[chunk.entity_path] += chunk.num_rows
        if "sim_time" in chunk.timeline_names:
            column = chunk.to_record_batch().column("sim_time").to_pylist()
            times[chunk.entity_path] += [t.total_seconds() if hasattr(t, "total_seconds") else t * 1e-9 for t in column]
    for entity in ("/world/terrain", "/world/srr/chassis", "/frames/srr/chassis", "/frames/srr2k/camera_left",
                   "/frames/srr/gripper", "/world/srr/gripper", "/world/beams/beam0", "/camera/srr/left",
                   "/observation/srr2k/fiducials", "/plots/srr/torque_z_nm", "/plots/srr2k/commanded_mps",
                   "/supervisor/log"):
        assert rows[entity] > 0, entity
    truth = [rcc.sim_truth_t.decode(e.data).utime * 1e-6 for e in lcm.EventLog(str(mission_run / "rcc.lcmlog"), "r")
             if e.channel == "SIM_TRUTH"]
    assert any(e.startswith("/world/srr2k/robot/") for e in rows), "no URDF geometry"
    chassis = times["/world/srr/chassis"]
    assert len(chassis) == len(truth) == len(times["/frames/srr2k/arm_slide"])
    assert min(chassis) == pytest.approx(min(truth), abs=1e-6)
    assert max(chassis) == pytest.approx(max(truth), abs=1e-6)
    assert max(truth) - min(truth) > 100          # the whole mission, not a slice
    states = sum(1 for e in lcm.EventLog(str(mission_run / "rcc.lcmlog"), "r") if e.channel == "RCC_SUPERVISOR_STATE")
    assert rows["/supervisor/log"] == states


def test_every_run_folder_has_a_top_down_animation_over_the_whole_mission(mission_run):
    gif = mission_run / "topdown.gif"
    with Image.open(gif) as image:
        frames = image.n_frames
        image.seek(0)
        first = image.convert("RGB").tobytes()
        image.seek(frames - 1)
        last = image.convert("RGB").tobytes()
    summary = json.loads((mission_run / "summary.json").read_text())
    assert frames >= summary["simulated_s"] / 2.0 - 2     # one frame per 2 s simulated
    assert first != last


def _copy_without(log, out, drop):
    writer = lcm.EventLog(str(out), "w", overwrite=True)
    kept = collections.Counter()
    index = collections.Counter()
    for e in lcm.EventLog(str(log), "r"):
        index[e.channel] += 1
        if drop(e.channel, index[e.channel]):
            continue
        writer.write_event(e.timestamp, e.channel, e.data)
        kept[e.channel] += 1
    writer.close()
    return kept


@pytest.mark.slow
def test_log_summary_reports_gaps_by_the_messages_counters(mission_run, tmp_path):
    from rcc_supervisor.lcm_decode import decode
    from rcc_supervisor.log_gaps import find_gaps

    log = mission_run / "rcc.lcmlog"
    # lcm-logger may itself have missed a message of this run: the copy's gaps add to the log's own.
    own = find_gaps((e.channel, decode(e.channel, e.data)) for e in lcm.EventLog(str(log), "r"))
    wrench, beats = own["RCC_WRENCH_SRR2K"], own["RCC_HEARTBEAT_EXECUTIVE"]
    gappy = tmp_path / "gappy.lcmlog"
    # 50 wrench messages of SRR2K (1000 F/T samples) and 3 executive heartbeats lost: two in a row
    # and one alone, each where the logger kept the neighbours (on a loaded machine it misses some
    # messages itself, and a drop beside one of those would lengthen its gap, not add one).
    counts = [decode(e.channel, e.data).count for e in lcm.EventLog(str(log), "r")
              if e.channel == "RCC_HEARTBEAT_EXECUTIVE"]
    samples = [(m.first_sample_index, m.n_samples) for m in
               (decode(e.channel, e.data) for e in lcm.EventLog(str(log), "r") if e.channel == "RCC_WRENCH_SRR2K")]

    def unbroken(first: int, last: int) -> bool:  # 1-based positions first-1 .. last+1 consecutive
        window = counts[first - 2:last + 1]
        return len(window) == last - first + 3 and all(b - a == 1 for a, b in zip(window, window[1:]))

    def samples_unbroken(first: int, last: int) -> bool:  # the same, by F/T sample index
        window = samples[first - 2:last + 1]
        return (len(window) == last - first + 3
                and all(a[0] + a[1] == b[0] for a, b in zip(window, window[1:])))

    pair = next((i for i in range(2, len(counts) - 2) if unbroken(i, i + 1)), None)
    single = next((i for i in range(pair + 4, len(counts) - 1) if unbroken(i, i)), None) if pair else None
    first_wrench = next((i for i in range(2001, len(samples) - 50) if samples_unbroken(i, i + 49)), None)
    assert pair and single and first_wrench, "the logged run has no unbroken stretch to drop messages from"
    assert sum(n for _first, n in samples[first_wrench - 1:first_wrench + 49]) == 1000
    _copy_without(log, gappy, lambda c, i: (c == "RCC_WRENCH_SRR2K" and first_wrench <= i <= first_wrench + 49)
                  or (c == "RCC_HEARTBEAT_EXECUTIVE" and i in (pair, pair + 1, single)))
    done = rcc_cli("log", "summary", str(gappy))
    assert done.returncode == 0, done.stderr
    assert (f"RCC_WRENCH_SRR2K: {wrench.missing + 1000} missing in {len(wrench.gaps) + 1} gap(s) "
            "by F/T sample index") in done.stdout
    assert f"RCC_HEARTBEAT_EXECUTIVE: {beats.missing + 3} missing in {len(beats.gaps) + 2} gap(s) by count" in done.stdout
    if not own["RCC_WRENCH_SRR"].gaps:
        assert "RCC_WRENCH_SRR:" not in done.stdout.split("gaps (")[1]
    plot = rcc_cli("log", "plot", str(gappy), "--out-dir", str(tmp_path / "plots"))
    assert plot.returncode == 0, plot.stderr


@pytest.mark.slow
def test_rcc_run_warns_when_its_log_has_gaps(mission_run, tmp_path, capsys):
    from rcc_supervisor.viewers.run_folder import finish_run_folder

    from rcc_supervisor.lcm_decode import decode
    from rcc_supervisor.log_gaps import find_gaps, gap_lines

    own = find_gaps((e.channel, decode(e.channel, e.data)) for e in lcm.EventLog(str(mission_run / "rcc.lcmlog"), "r"))
    said = (mission_run / "rcc-run.stderr").read_text()
    assert ("has gaps" in said) == bool(gap_lines(own))    # rcc run said so exactly when it had any
    status = own["RCC_ROVER_STATUS_SRR"]
    gappy = tmp_path / "rcc.lcmlog"
    _copy_without(mission_run / "rcc.lcmlog", gappy, lambda c, i: c == "RCC_ROVER_STATUS_SRR" and i == 100)
    written = finish_run_folder(gappy, tmp_path)
    err = capsys.readouterr().err
    assert "has gaps" in err
    assert f"RCC_ROVER_STATUS_SRR: {status.missing + 1} missing in {len(status.gaps) + 1} gap(s) by tick" in err
    assert [p.name for p in written] == ["topdown.gif"]


def test_plot_lines_break_at_a_gap():
    from rcc_supervisor.log_series import _break_lines
    from rcc_supervisor.log_gaps import ChannelGaps, Gap

    t, v = [0.0, 0.1, 0.2, 1.0, 1.1], [1.0, 2.0, 3.0, 4.0, 5.0]
    report = ChannelGaps("X", "tick", gaps=[Gap(7, 200_000, 1_000_000)])
    _break_lines((t, v), report)
    assert t[:3] == [0.0, 0.1, 0.2] and t[3] != t[3] and t[4:] == [1.0, 1.1]
    assert v[3] != v[3]


@pytest.mark.parametrize("args", [["log", "export", "{missing}", "--out", "{out}"],
                                  ["log", "export", "{garbage}", "--out", "{out}"],
                                  ["log", "summary", "{garbage}"],
                                  ["view", "{empty_dir}"],
                                  ["view", "{missing}"]])
def test_bad_input_is_a_clear_error_without_a_traceback(args, tmp_path):
    garbage = tmp_path / "garbage.lcmlog"
    garbage.write_bytes(bytes(range(256)) * 20)
    (tmp_path / "empty").mkdir()
    names = {"missing": str(tmp_path / "nothere.lcmlog"), "garbage": str(garbage), "out": str(tmp_path / "x.mcap"),
             "empty_dir": str(tmp_path / "empty")}
    done = rcc_cli(*[a.format(**names) for a in args])
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert any(name in done.stderr for name in ("nothere.lcmlog", "garbage.lcmlog", "empty")), done.stderr
