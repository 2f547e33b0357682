"""`rcc observe --rover srr --out-dir DIR`: ask a running executive for one stereo observation of the
structure's fiducials, print it, and save both cameras' images with the detections, matches and
fitted model drawn on them."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import rcc

from .. import _channels as channels
from ..executive_link import ExecutiveLink, LcmUnavailable, NoExecutive, with_receive_buffer

Cmd = rcc.command_t
OBSERVATION_CHANNELS = {"srr": channels.RCC_OBSERVATION_SRR, "srr2k": channels.RCC_OBSERVATION_SRR2K}
IMAGE_CHANNELS = {"srr": channels.RCC_IMAGE_SRR, "srr2k": channels.RCC_IMAGE_SRR2K}


def format_observation(o: rcc.fiducial_observation_t) -> str:
    if not o.valid:
        return f"{o.rover}: not visible after {o.attempts} attempt(s): {o.reason}"
    return (f"{o.rover}: X {o.range_x_m:.4f} m, Y {o.lateral_y_m:+.4f} m at the grasp point; "
            f"ranges left {o.range_left_m:.4f} / right {o.range_right_m:.4f} m "
            f"(dX_T {o.delta_x_t_m * 1000:+.1f} mm over dY_T {o.delta_y_t_m:.3f} m); "
            f"heading {math.degrees(o.heading_rad):+.2f} deg; residual {o.residual_m * 1000:.2f} mm; "
            f"{o.n_points} points, {o.attempts} attempt(s)")


def main(args) -> int:
    rovers = ["srr", "srr2k"] if args.rover == "both" else [args.rover]
    try:
        link = ExecutiveLink(with_receive_buffer(args.lcm_url) if args.out_dir else args.lcm_url)
        link.self_test()
    except LcmUnavailable as error:
        print(f"rcc observe: {error}", file=sys.stderr)
        return 3
    observations, images = {}, []
    with link:
        def on_observation(channel, data):  # the executive's only (its mac), this session's only
            observation = link.inbox.open(channel, rcc.fiducial_observation_t, data)
            if observation is not None and observation.session_id == link.session_id:
                observations.setdefault((observation.rover, observation.seq), observation)

        def on_image(channel, data):
            image = link.inbox.open(channel, rcc.image_t, data)
            if image is not None and image.session_id == link.session_id:
                images.append(image)

        for rover in rovers:
            link.subscribe(OBSERVATION_CHANNELS[rover], on_observation)
            link.subscribe(IMAGE_CHANNELS[rover], on_image)
        try:
            link.wait_for_executive(args.timeout_s)
        except NoExecutive as error:
            print(f"rcc observe: {error}", file=sys.stderr)
            return 1
        link.start_heartbeat()
        exchange = link.request(Cmd.KIND_OBSERVE, rover="" if args.rover == "both" else args.rover,
                                observe_repeats=args.repeats,
                                observe_images=Cmd.IMAGES_FULL if args.out_dir else Cmd.IMAGES_NONE)
        if not exchange.ack.accepted:
            print(f"rcc observe: refused: {exchange.ack.reason}", file=sys.stderr)
            return 1
        result = link.wait_result(exchange, 60.0)
        link.spin(0.2)
        link.stop_heartbeat()
    seq = exchange.command.seq
    valid = True
    for rover in rovers:
        o = observations.get((rover, seq))
        if o is None:
            print(f"rcc observe: no observation of {rover} arrived", file=sys.stderr)
            return 1
        print(format_observation(o))
        valid = valid and o.valid
    if args.out_dir:
        out = Path(args.out_dir)
        out.mkdir(parents=True, exist_ok=True)
        for image in images:
            if image.seq != seq or image.session_id != link.session_id:
                continue
            path = out / f"{image.rover}_{image.camera}.png"
            path.write_bytes(bytes(image.data))
            print(f"wrote {path} ({image.width}x{image.height})")
    if result.reason:
        print(f"result: {result.reason}")
    return 0 if valid else 1

