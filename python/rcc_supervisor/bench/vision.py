"""`rcc bench vision`: accuracy of the stereo fiducial observation against truth, and its speed.

Accuracy: a grid of ranges (X of the grasp point, rover frame) and headings of the structure
relative to the rover; per cell `--trials` pairs, each with a random lateral offset (±10 cm), a
random chassis roll and pitch (±1°, the rover on sand), fresh noise and clutter. The scene is a
three-course stack (each beam offset laterally from the one below, as in Fig. 1); the rover
observes the top beam's left end. Errors are estimate − truth (truth from the same poses, never
read by the estimator); mean and 95th percentile of |error|; valid fraction = valid / trials.

Speed (one core: the process is pinned to one CPU and OpenCV to one thread): median ms per
stereo pair of render, of detect (the whole pipeline from pixels to the observation), and of
OpenCV's ArUco detector (cv::aruco::detectMarkers, DICT_4X4_50, default parameters) on pairs of
the same size and scene with ArUco markers rendered in place of the discs.

JSON (these keys; extra keys: the means, max errors, counts and a `meta` block):
    {"accuracy": [{"range_m": 1.5, "heading_deg": 10, "range_err_p95_m": ...,
                   "lateral_err_p95_m": ..., "heading_err_p95_deg": ..., "valid_fraction": ...},
                  ...],
     "render_ms_median": ..., "detect_ms_median": ..., "aruco_detect_ms_median": ...}
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass

import numpy as np

from ..rotations import rot_x, rot_y, rot_z

DEFAULT_RANGES_M = (0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0)
DEFAULT_HEADINGS_DEG = (-20.0, -10.0, 0.0, 10.0, 20.0)
COURSE_OFFSET_M = 0.08  # lateral offset of each course from the one below (alternating)


def _core():
    from rcc_supervisor import _core  # noqa: PLC0415 (compiled module, imported on use)

    return _core



def pose(rotation: np.ndarray, translation) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = translation
    return t


@dataclass
class Setup:
    """One rover placement in front of a structure: poses (world) and the observed beam."""

    world_from_chassis: np.ndarray
    beams: list  # _core.BeamInstance, index 0 is the observed (top) beam
    observed: int
    left_end: bool


def structure_beams(geometry, courses: int = 3, course_offset_m: float = COURSE_OFFSET_M):
    """Beams of a stacked wall along world y, front faces toward -x; course 0 on the ground.
    Returns the BeamInstances, the top course first."""
    core = _core()
    beams = []
    for k in range(courses):
        z = geometry.height_m * (k + 0.5)
        y = course_offset_m if k % 2 == 1 else 0.0
        beams.append(core.BeamInstance(pose(np.eye(3), [0.0, y, z]), geometry))
    return beams[::-1]


def place_rover(geometry, top_beam_pose: np.ndarray, range_m: float, lateral_m: float,
                heading_rad: float, chassis_height_m: float, roll_rad: float = 0.0,
                pitch_rad: float = 0.0, left_end: bool = True) -> np.ndarray:
    """world_from_chassis such that the observed end's grasp point (on the front face) is at
    (range_m, lateral_m) in the rover frame and the beam's heading there is heading_rad
    (atan2(u_x, u_y) of the beam's +y axis u in the rover frame), chassis centre at
    chassis_height_m above the ground."""
    sign = 1.0 if left_end else -1.0
    grasp_beam = np.array([-geometry.width_m / 2.0,
                           sign * (geometry.length_m / 2.0 - geometry.grasp_inset_m), 0.0, 1.0])
    grasp_world = top_beam_pose @ grasp_beam
    beam_yaw = math.atan2(top_beam_pose[1, 1], top_beam_pose[0, 1]) - math.pi / 2.0
    rover_yaw = beam_yaw + heading_rad  # heading = rover yaw - beam yaw
    rotation = rot_z(rover_yaw) @ rot_y(pitch_rad) @ rot_x(roll_rad)
    # Grasp point in the rover frame: (range, lateral, z_rel); solve for the chassis position.
    z_rel = grasp_world[2] - chassis_height_m
    position = grasp_world[:3] - rotation @ np.array([range_m, lateral_m, z_rel])
    world_from_chassis = pose(rotation, position)
    return world_from_chassis


def make_setup(range_m: float, heading_deg: float, rng: np.random.Generator, geometry,
               chassis_height_m: float = 0.125, carried_beam: bool = False,
               lateral_span_m: float = 0.10, tilt_deg: float = 1.0) -> Setup:
    core = _core()
    beams = structure_beams(geometry)
    lateral = float(rng.uniform(-lateral_span_m, lateral_span_m))
    roll = math.radians(float(rng.uniform(-tilt_deg, tilt_deg)))
    pitch = math.radians(float(rng.uniform(-tilt_deg, tilt_deg)))
    world_from_chassis = place_rover(geometry, beams[0].world_from_beam, range_m, lateral,
                                     math.radians(heading_deg), chassis_height_m, roll, pitch)
    # Truth may differ from the request by the roll/pitch; the truth observation is recomputed.
    if carried_beam:
        # The rover's own beam, held at the arm's carry pose (0.5 m ahead, 0.4 m above ground).
        carry = world_from_chassis @ pose(np.eye(3), [0.5 + geometry.width_m / 2.0,
                                                       -(geometry.length_m / 2.0 - geometry.grasp_inset_m),
                                                       0.40 - chassis_height_m])
        beams.append(core.BeamInstance(carry, geometry))
    return Setup(world_from_chassis, beams, 0, True)


def percentile(values, q):
    return float(np.percentile(np.asarray(values, dtype=float), q)) if len(values) else float("nan")


def accuracy_cell(renderer, observer, geometry, range_m, heading_deg, trials, rng,
                  carried_beam=False):
    core = _core()
    errors = {"range": [], "lateral": [], "heading": []}
    valid = 0
    for _ in range(trials):
        setup = make_setup(range_m, heading_deg, rng, geometry, carried_beam=carried_beam)
        left, right = renderer.render(setup.world_from_chassis, core.VisionScene(setup.beams, []))
        obs = observer.observe(left, right, core.EndSelection.LEFT)
        truth = core.truth_observation(setup.world_from_chassis,
                                       setup.beams[setup.observed].world_from_beam, geometry,
                                       setup.left_end)
        if not obs.valid:
            continue
        valid += 1
        errors["range"].append(abs(obs.range_x_m - truth.range_x_m))
        errors["lateral"].append(abs(obs.lateral_y_m - truth.lateral_y_m))
        errors["heading"].append(abs(math.degrees(obs.heading_rad - truth.heading_rad)))
    cell = {"range_m": range_m, "heading_deg": heading_deg}
    for name, unit in (("range", "m"), ("lateral", "m"), ("heading", "deg")):
        cell[f"{name}_err_mean_{unit}"] = (statistics.fmean(errors[name]) if errors[name]
                                           else float("nan"))
        cell[f"{name}_err_p95_{unit}"] = percentile(errors[name], 95)
        cell[f"{name}_err_max_{unit}"] = max(errors[name]) if errors[name] else float("nan")
    cell["valid_fraction"] = valid / trials if trials else float("nan")
    cell["trials"] = trials
    return cell


def timing(renderer, observer, geometry, pairs, rng):
    core = _core()
    render_ms, detect_ms, aruco_ms = [], [], []
    aruco_found = 0
    for _ in range(pairs):
        setup = make_setup(1.5, 10.0, rng, geometry)
        scene = core.VisionScene(setup.beams, [])
        t0 = time.perf_counter()
        left, right = renderer.render(setup.world_from_chassis, scene)
        t1 = time.perf_counter()
        observer.observe(left, right, core.EndSelection.LEFT)
        t2 = time.perf_counter()
        render_ms.append((t1 - t0) * 1e3)
        detect_ms.append((t2 - t1) * 1e3)
        a_left, a_right = renderer.render_aruco(setup.world_from_chassis, scene, 0.03)
        t3 = time.perf_counter()
        found = core.aruco_detect(a_left) + core.aruco_detect(a_right)
        t4 = time.perf_counter()
        aruco_ms.append((t4 - t3) * 1e3)
        aruco_found += found
    return {
        "render_ms_median": statistics.median(render_ms),
        "detect_ms_median": statistics.median(detect_ms),
        "aruco_detect_ms_median": statistics.median(aruco_ms),
        "aruco_markers_found_per_pair": aruco_found / pairs if pairs else float("nan"),
    }


def pin_one_core() -> str:
    try:
        cpus = sorted(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpus[-1]})
        return f"pinned to cpu {cpus[-1]}"
    except (AttributeError, OSError) as error:  # not Linux
        return f"not pinned ({error})"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", metavar="FILE", help="write the results as JSON to FILE")
    parser.add_argument("--rover", choices=("srr", "srr2k"), default="srr",
                        help="whose camera (config [cameras.<rover>]); default srr")
    from ..cli import add_config_options

    add_config_options(parser)
    parser.add_argument("--trials", type=int, default=20, help="pairs per grid cell (default 20)")
    parser.add_argument("--timing-pairs", type=int, default=60,
                        help="pairs timed for the speed figures (default 60)")
    parser.add_argument("--seed", type=int, default=5, help="seed of poses, noise and clutter")
    parser.add_argument("--ranges-m", type=float, nargs="+", default=list(DEFAULT_RANGES_M),
                        metavar="M", help="grasp-point ranges X, m")
    parser.add_argument("--headings-deg", type=float, nargs="+", default=list(DEFAULT_HEADINGS_DEG),
                        metavar="DEG", help="structure headings, degrees")
    parser.add_argument("--carried-beam", action="store_true",
                        help="include the rover's own carried beam in view (occludes at short range)")


def run(args: argparse.Namespace) -> int:
    core = _core()
    pinned = pin_one_core()
    core.vision_set_num_threads(1)
    config = core.load_config(list(args.config), list(args.overrides))
    camera = config.cameras.of(args.rover)
    geometry = core.BeamGeometry()
    renderer = core.StereoRenderer(camera, config.vision.render, args.seed)
    observer = core.StereoObserver(camera, config.vision, geometry)
    rng = np.random.default_rng(args.seed)

    accuracy = []
    for range_m in args.ranges_m:
        for heading_deg in args.headings_deg:
            cell = accuracy_cell(renderer, observer, geometry, range_m, heading_deg, args.trials,
                                 rng, args.carried_beam)
            accuracy.append(cell)
    speed = timing(renderer, observer, geometry, args.timing_pairs, rng)
    result = {
        "accuracy": accuracy,
        "render_ms_median": speed["render_ms_median"],
        "detect_ms_median": speed["detect_ms_median"],
        "aruco_detect_ms_median": speed["aruco_detect_ms_median"],
        "meta": {
            "rover": args.rover,
            "seed": args.seed,
            "trials_per_cell": args.trials,
            "timing_pairs": args.timing_pairs,
            "image": [camera.width_px, camera.height_px],
            "cores": pinned,
            "aruco_markers_found_per_pair": speed["aruco_markers_found_per_pair"],
            "note": "timings include the Python binding call (~0.05 ms); the machine is shared",
        },
    }
    print(format_table(result))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(result, out, indent=2)
            out.write("\n")
    return 0


def format_table(result: dict) -> str:
    lines = [
        "range_m heading_deg  valid  range_p95_mm lateral_p95_mm heading_p95_deg"
        "  (means: range_mm lateral_mm heading_deg)",
    ]
    for c in result["accuracy"]:
        lines.append(
            f"{c['range_m']:7.2f} {c['heading_deg']:11.1f} {c['valid_fraction']:6.2f}"
            f" {c['range_err_p95_m'] * 1e3:13.2f} {c['lateral_err_p95_m'] * 1e3:14.2f}"
            f" {c['heading_err_p95_deg']:15.3f}   ({c['range_err_mean_m'] * 1e3:.2f}"
            f" {c['lateral_err_mean_m'] * 1e3:.2f} {c['heading_err_mean_deg']:.3f})")
    lines.append(f"render_ms_median {result['render_ms_median']:.2f}  detect_ms_median "
                 f"{result['detect_ms_median']:.2f}  aruco_detect_ms_median "
                 f"{result['aruco_detect_ms_median']:.2f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="rcc bench vision", description=__doc__.splitlines()[0])
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
