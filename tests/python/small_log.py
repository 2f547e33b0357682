"""A small lcm-logger log written with the real message types, for tests that draw or export a
run without running one: two rovers driving along x for 190 s of simulated time past the
mission's steps (STEPS: a 3 s grasp between a long storage and a long transport), every F/T
sample of both wrists, SIM_TRUTH every 0.5 s and the supervisor's state every 2 s, then its END; with
`images`, a stereo pair of 256 x 192 PNGs (4x downscaled) from each rover at 20 s and 150 s."""

from __future__ import annotations

import io
import itertools
import math
from pathlib import Path

import lcm

import rcc

STEPS = [("storage", 0.0, 40.0), ("grasp", 40.0, 43.0), ("transport", 43.0, 120.0), ("phase1", 120.0, 150.0),
         ("phase2", 150.0, 170.0), ("place", 170.0, 176.0), ("verify", 176.0, 178.0), ("depart", 178.0, 190.0)]


def _truth(t_s: float) -> rcc.sim_truth_t:
    m = rcc.sim_truth_t()
    m.utime, m.step = int(t_s * 1e6), int(t_s * 200)
    x = -4.0 + 0.045 * t_s
    bodies = [("srr/chassis", (x, 0.65, 0.2)), ("srr/gripper", (x + 0.5, 0.6, 0.4)),
              ("srr2k/chassis", (x, -0.8, 0.2)), ("srr2k/gripper", (x + 0.5, -0.6, 0.4)),
              ("beam1/carried" if t_s > 43 else "beam1/storage", (x + 0.5, 0.0, 0.4)),
              ("beam2/storage", (-2.6, 0.0, 0.3))]
    m.n_bodies = len(bodies)
    m.body_names = [name for name, _ in bodies]
    m.position_m = [list(p) for _, p in bodies]
    m.quaternion_wxyz = [[1.0, 0.0, 0.0, 0.0] for _ in bodies]
    m.linear_velocity_mps = [[0.0, 0.0, 0.0] for _ in bodies]
    m.angular_velocity_radps = [[0.0, 0.0, 0.0] for _ in bodies]
    m.seated = [False for _ in bodies]
    return m


def _wrench(rover: str, tick: int) -> rcc.wrench_t:
    m = rcc.wrench_t()
    m.rover, m.frame, m.n_samples, m.first_sample_index = rover, f"{rover}/wrist_ft", 20, tick * 20
    m.sample_utime = [int((tick * 20 + i) * 5000) for i in range(20)]
    m.utime = m.sample_utime[-1]
    m.force_n = [[0.0, 3.0 * math.sin(t * 1e-6 / 7.0), -20.0] for t in m.sample_utime]
    m.torque_nm = [[0.0, 0.0, 0.8 * math.sin(t * 1e-6 / 5.0)] for t in m.sample_utime]
    m.saturated = [False] * 20
    return m


def _state(t_s: float, step: str, state: str) -> rcc.supervisor_state_t:
    m = rcc.supervisor_state_t()
    m.utime, m.mission_step, m.fsm_state, m.leader, m.target = int(t_s * 1e6), step, state, "srr", "structure"
    m.range_x_m = m.lateral_y_m = m.heading_rad = m.correction_x_m = m.correction_y_m = [math.nan, math.nan]
    return m


def _image(rover: str, camera: str, t_s: float) -> rcc.image_t:
    from PIL import Image

    png = io.BytesIO()
    Image.new("L", (256, 192), 40).save(png, format="PNG")
    m = rcc.image_t()
    m.utime, m.rover, m.camera, m.attempt = int(t_s * 1e6), rover, camera, 1
    m.width, m.height, m.downscale, m.format = 256, 192, 4, rcc.image_t.FORMAT_PNG
    m.data = png.getvalue()
    m.size = len(m.data)
    m.mac = bytes(32)
    return m


def write_small_log(path: Path, images: bool = False) -> Path:
    log = lcm.EventLog(str(path), "w", overwrite=True)
    wall = itertools.count(1_000_000, 1000)
    for tick in range(0, 1900):
        t_s = tick * 0.1
        if tick % 5 == 0:
            log.write_event(next(wall), "SIM_TRUTH", _truth(t_s).encode())
        for rover in ("srr", "srr2k"):
            log.write_event(next(wall), f"RCC_WRENCH_{rover.upper()}", _wrench(rover, tick).encode())
        if images and tick in (200, 1500):
            for rover in ("srr", "srr2k"):
                for camera in ("left", "right"):
                    log.write_event(next(wall), f"RCC_IMAGE_{rover.upper()}", _image(rover, camera, t_s).encode())
        if tick % 20 == 0:
            step = next(name for name, start, end in STEPS if start <= t_s < end or name == "depart")
            state = "ALIGNED" if step in ("storage", "phase1", "phase2") and tick % 40 == 0 else "FINE"
            log.write_event(next(wall), "RCC_SUPERVISOR_STATE", _state(t_s, step, state).encode())
    log.write_event(next(wall), "RCC_SUPERVISOR_STATE", _state(t_s, "depart", "END").encode())   # the runner's last
    log.close()
    return path


