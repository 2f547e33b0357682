"""Writes the seed corpus of the fuzz targets (tests/fuzz/corpus/, committed): one encoded
command of every kind (unsigned, and signed with the target's fixed key), heartbeats, and the
configuration files with a few overrides. Run with the project's venv after a build:
    .venv/bin/python tests/fuzz/make_seeds.py
"""

from __future__ import annotations

import shutil
from pathlib import Path

import rcc
from rcc_supervisor import auth

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
KEY = bytes((i * 7 + 1) % 256 for i in range(32))  # the key of fuzz_command_admission.cc


def strip_comments(text: str) -> str:
    lines = []
    for line in text.splitlines():
        code = line.split("#", 1)[0].rstrip() if '"' not in line else line.rstrip()
        if code.strip():
            lines.append(code)
    return "\n".join(lines) + "\n"


def main() -> None:
    commands = HERE / "corpus" / "command_admission"
    toml = HERE / "corpus" / "toml_config"
    for folder in (commands, toml):
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
    kinds = {n: getattr(rcc.command_t, n) for n in dir(rcc.command_t) if n.startswith("KIND_")}
    for name, kind in sorted(kinds.items()):
        for signed in (False, True):
            c = rcc.command_t()
            c.session_id, c.seq, c.kind, c.leader_delay_s = 42, 101, kind, -1.0
            if kind in (rcc.command_t.KIND_DRIVE, rcc.command_t.KIND_CRAB):
                c.distance_m, c.velocity_control = 0.1, True
            if kind == rcc.command_t.KIND_TURN:
                c.angle_rad = 0.1
            if kind in (rcc.command_t.KIND_INDEPENDENT_DRIVE, rcc.command_t.KIND_INDEPENDENT_CRAB):
                c.srr_distance_m, c.srr2k_distance_m = 0.01, -0.01
            if kind == rcc.command_t.KIND_INDEPENDENT_TURN:
                c.srr_angle_rad, c.srr2k_angle_rad = 0.01, -0.02
            if kind == rcc.command_t.KIND_ARM:
                c.rover, c.arm_reach_m, c.arm_height_m = "srr", 0.5, 0.1
            if kind == rcc.command_t.KIND_OBSERVE:
                c.rover, c.observe_repeats, c.observe_images = "srr2k", 3, 1
            if kind == rcc.command_t.KIND_SET_ROLES:
                c.leader = "srr2k"
            if kind == rcc.command_t.KIND_RESET_WORLD:
                c.world_seed, c.set_start, c.start_x_m, c.start_grasped = 7, True, 1.0, True
            if kind == rcc.command_t.KIND_INJECT_FAULT:
                c.leader_delay_s, c.fault, c.rover = 0.0, "ft_spike_force_y", "srr"
                c.fault_start_s, c.fault_duration_s, c.fault_magnitude = 2.0, 0.1, 80.0
            if kind == rcc.command_t.KIND_HELLO:
                c.seq, c.leader_delay_s = 0, 0.0
                c.session_nonce_high, c.session_nonce_low = 0x0123456789ABCDEF, -2
            data = auth.sign(c, KEY if signed else None, wall_utime=1_700_000_000_000_000)
            (commands / f"{name.lower()}{'-signed' if signed else ''}.bin").write_bytes(data)
    beat = rcc.heartbeat_t()
    beat.sender, beat.session_id, beat.count = "rcc-supervisor", 42, 5
    (commands / "heartbeat.bin").write_bytes(auth.sign(beat, None))
    (commands / "heartbeat-signed.bin").write_bytes(auth.sign(beat, KEY))
    # The fault command's own corpus: one valid command per fault (and a bad name).
    faults_dir = HERE / "corpus" / "fault_command"
    shutil.rmtree(faults_dir, ignore_errors=True)
    faults_dir.mkdir(parents=True)
    from rcc_supervisor.faults import FAULTS
    for name, (per_rover, magnitude_key) in sorted(FAULTS.items()) + [("no_such_fault", (False, None))]:
        c = rcc.command_t()
        c.session_id, c.seq, c.kind, c.utime = 42, 101, rcc.command_t.KIND_INJECT_FAULT, 1_000_000
        c.fault, c.rover = name, "srr2k" if per_rover else ""
        c.fault_start_s = 2.0
        c.fault_duration_s = 0.0 if name == "executive_abort" else 0.5
        c.fault_magnitude = 0.25 if magnitude_key else 0.0
        (faults_dir / f"{name}.bin").write_bytes(auth.sign(c, KEY, wall_utime=1_700_000_000_000_000))
    # The configuration files without their comments (every key and section kept): parsing cost
    # grows with the input's length, and comments are most of these files. rcc.toml also whole,
    # comments included.
    for path in sorted((ROOT / "config").glob("*.toml")) + sorted((ROOT / "config" / "scenarios").glob("*.toml")):
        (toml / path.name).write_text(strip_comments(path.read_text()))
    shutil.copy(ROOT / "config" / "rcc.toml", toml / "rcc-with-comments.toml")
    for i, text in enumerate(["safety.max_torque_z_nm=3.5", "formation.leader=\"srr2k\"",
                              "executive.key_file=\"/tmp/k\"", "[executive]\nopen_stop = true\n",
                              "timing.physics_dt_s=0.0025"]):
        (toml / f"override-{i}.toml").write_text(text)
    print(f"wrote {len(list(commands.iterdir()))} command seeds, {len(list(toml.iterdir()))} TOML seeds")


if __name__ == "__main__":
    main()
