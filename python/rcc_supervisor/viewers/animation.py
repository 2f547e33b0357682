"""The top-down animation of a run (GIF, Pillow): the rovers (chassis and wheels), their arms, every
beam, the structure's and the storage's pads, seen from above, with the simulated time, the
mission step, the alignment state and the last action of the supervisor written on each frame.

One frame per `frame_period_s` of simulated time (SIM_TRUTH sample at or before it); the
supervisor's text is that of the last RCC_SUPERVISOR_STATE at or before the frame. The view
fits every body the run ever had, with a margin. Every frame has a scale bar (a round length near a
sixth of the width, in metres) and a key to the colours: the rovers, and the beams carried, stored,
in the structure (a placed beam once SIM_TRUTH has it seated) and loose. Each rover's name is
written on white beside it, on the side away from the other rover, clear of its drawing
(rover_label_box). `write_animation(log, out)` returns the path.
"""

from __future__ import annotations

import bisect
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

import rcc

from . import scene
from .run_log import RunLog

WIDTH, HEIGHT = 960, 540
BANNER = 64     # px of text at the top


def _rgb(c) -> tuple[int, int, int]:
    return tuple(int(round(255 * v)) for v in c[:3])


class _View:
    """World x-y (m) -> pixels, x to the right, y up, equal scales."""

    def __init__(self, xs: np.ndarray, ys: np.ndarray):
        margin = 0.8
        x0, x1 = float(xs.min()) - margin, float(xs.max()) + margin
        y0, y1 = float(ys.min()) - margin, float(ys.max()) + margin
        self.scale = min(WIDTH / (x1 - x0), (HEIGHT - BANNER) / (y1 - y0))
        self.cx, self.cy = (x0 + x1) / 2.0, (y0 + y1) / 2.0

    def __call__(self, points) -> list[tuple[float, float]]:
        p = np.atleast_2d(points)
        u = WIDTH / 2.0 + (p[:, 0] - self.cx) * self.scale
        v = BANNER + (HEIGHT - BANNER) / 2.0 - (p[:, 1] - self.cy) * self.scale
        return list(zip(u.tolist(), v.tolist()))


KEY = (("SRR", "srr"), ("SRR2K", "srr2k"), ("beam carried", "beam/carried"), ("beam stored", "beam/storage"),
       ("beam in the structure", "beam/structure"), ("beam loose", "beam/free"))


def scale_bar_m(metres_per_pixel: float, width_px: int = WIDTH) -> float:
    """The round length (1, 2 or 5 x 10^k m) nearest below a sixth of the frame's width."""
    target = width_px / 6.0 * metres_per_pixel
    exponent = np.floor(np.log10(target))
    for mantissa in (5.0, 2.0, 1.0):
        if mantissa * 10 ** exponent <= target:
            return float(mantissa * 10 ** exponent)
    return float(10 ** exponent)


def _draw_key(draw, view: "_View", font) -> None:
    """The scale bar at the bottom left and the colour key at the bottom right."""
    length_m = scale_bar_m(1.0 / view.scale)
    x0, y = 16, HEIGHT - 20
    x1 = x0 + length_m * view.scale
    draw.rectangle([x0 - 6, y - 22, x1 + 6, y + 10], fill=INK["white"])
    draw.line([(x0, y), (x1, y)], fill=INK["black"], width=3)
    for x in (x0, x1):
        draw.line([(x, y - 5), (x, y + 5)], fill=INK["black"], width=2)
    draw.text((x0, y - 20), f"{length_m:g} m", fill=INK["black"], font=font)
    row_px = 17
    left = WIDTH - 190
    top = HEIGHT - 8 - row_px * len(KEY)
    draw.rectangle([left - 8, top - 6, WIDTH - 6, HEIGHT - 4], fill=INK["white"])
    for k, (label, colour) in enumerate(KEY):
        v = top + k * row_px
        draw.rectangle([left, v + 2, left + 18, v + 12], fill=_rgb(scene.COLOURS[colour]), outline=INK["outline"])
        draw.text((left + 26, v), label, fill=INK["black"], font=font)


LABEL_PAD = 3   # px between a rover's label and its drawing, and around the label's text


def rover_label_box(points_px: list[tuple[float, float]], text_px: tuple[int, int], above: bool) -> tuple:
    """The box (u0, v0, u1, v1) of a rover's label: the text (width, height) with LABEL_PAD around
    it, centred on the rover's drawn points and clear of them by LABEL_PAD, above or below them,
    kept inside the frame below the banner."""
    us, vs = [p[0] for p in points_px], [p[1] for p in points_px]
    w, h = text_px[0] + 2 * LABEL_PAD, text_px[1] + 2 * LABEL_PAD
    u0 = min(max((min(us) + max(us) - w) / 2.0, 0.0), WIDTH - w)
    v0 = min(vs) - LABEL_PAD - h if above else max(vs) + LABEL_PAD
    v0 = min(max(v0, BANNER), HEIGHT - h)
    return (u0, v0, u0 + w, v0 + h)


def _draw_rover_label(draw, view: "_View", rover: str, bodies: dict, shapes: list, font) -> None:
    """The rover's name on white, on the side away from the other rover (outward from the team)."""
    outlines = [view(o) for o in (scene.footprint(shape, bodies) for shape in shapes) if o is not None]
    if not outlines:
        return
    mine = bodies.get(f"{rover}/chassis")
    others = [bodies[f"{r}/chassis"] for r in scene.ROVERS if r != rover and f"{r}/chassis" in bodies]
    above = mine is None or not others or mine[0][1] >= others[0][0][1]
    text = rover.upper()
    left, top, right, bottom = draw.textbbox((0, 0), text, font=font, anchor="lt")
    box = rover_label_box([p for outline in outlines for p in outline], (right - left, bottom - top), above)
    draw.rectangle(box, fill=INK["white"])
    draw.text((box[0] + LABEL_PAD - left, box[1] + LABEL_PAD - top), text, fill=INK["black"], font=font, anchor="lt")


# Colours drawn besides scene.COLOURS: text, outlines, the banner and the key's boxes.
INK = {"black": (0, 0, 0), "white": (255, 255, 255), "outline": (20, 20, 20), "beam outline": (40, 30, 20),
       "detail": (60, 60, 60), "headline": (120, 0, 120)}
RAMP_STEPS = 8   # antialiased text: this many blends of each ink over each ground it is written on


def _palette() -> Image.Image:
    """A "P" image holding every colour a frame draws (scene.COLOURS, INK) and blends of the text's
    inks over white and the terrain, so that a frame maps onto it pixel by pixel (no dither):
    a fixed palette is six times faster than quantizing every frame."""
    solids = [_rgb(c) for c in scene.COLOURS.values()] + list(INK.values())
    grounds = [INK["white"], _rgb(scene.COLOURS["terrain"])]
    blends = [tuple(round(g[i] + (ink[i] - g[i]) * k / RAMP_STEPS) for i in range(3))
              for g in grounds for ink in (INK["black"], INK["detail"], INK["headline"])
              for k in range(1, RAMP_STEPS)]
    colours = list(dict.fromkeys(solids + blends))[:256]
    flat = [v for c in colours for v in c] + [0, 0, 0] * (256 - len(colours))
    palette = Image.new("P", (1, 1))
    palette.putpalette(flat)
    return palette


def _font(size: int):
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1 has no sized default font
        return ImageFont.load_default()


def write_animation(log: RunLog, out: Path, frame_period_s: float = 2.0, frame_ms: int = 60) -> Path:
    out = Path(out)
    truths = [e.message for e in log.of_type(rcc.sim_truth_t)]
    if not truths:
        raise ValueError(f"{log.path}: no SIM_TRUTH in the log, nothing to animate")
    states = [(e.sim_utime, e.message) for e in log.of_type(rcc.supervisor_state_t)]
    state_times = [t for t, _ in states]
    world = log.world
    rovers = {r: scene.rover_shapes(world, r) for r in scene.ROVERS}
    statics = [s for s in scene.static_shapes(world) if s.entity != "terrain"]
    all_xy = np.array([p[:2] for t in truths[:: max(1, len(truths) // 200)] for p in t.position_m])
    view = _View(all_xy[:, 0], all_xy[:, 1])
    big, small = _font(18), _font(14)

    truth_times = [t.utime for t in truths]
    frames = []
    start, end = truth_times[0], truth_times[-1]
    period = int(frame_period_s * 1e6)
    trail = {r: [] for r in scene.ROVERS}
    palette = _palette()
    for frame_time in list(range(start, end, period)) + [end]:
        truth = truths[max(0, bisect.bisect_right(truth_times, frame_time) - 1)]
        bodies = scene.truth_bodies(truth)
        image = Image.new("RGB", (WIDTH, HEIGHT), _rgb(scene.COLOURS["terrain"]))
        draw = ImageDraw.Draw(image)
        for shape in statics:
            (u, v), = view([shape.position[:2]])
            r = shape.size[0] / 2.0 * view.scale
            draw.ellipse([u - r, v - r, u + r, v + r], fill=_rgb(scene.COLOURS["pad"]))
        for rover in scene.ROVERS:
            if f"{rover}/chassis" in bodies:
                trail[rover].append(bodies[f"{rover}/chassis"][0][:2])
                if len(trail[rover]) > 1:
                    draw.line(view(trail[rover]), fill=_rgb(scene.COLOURS[rover]), width=1)
        seated = {n for n, on_seat in zip(truth.body_names, truth.seated) if on_seat}
        for name in bodies:
            if name.startswith("beam"):
                shape = scene.beam_shape(world, name)
                colour = scene.COLOURS["beam/structure"] if name in seated else shape.colour
                draw.polygon(view(scene.footprint(shape, bodies)), fill=_rgb(colour), outline=INK["beam outline"])
        for rover in scene.ROVERS:
            for shape in rovers[rover]:
                outline = scene.footprint(shape, bodies)
                if outline is not None:
                    draw.polygon(view(outline), fill=_rgb(shape.colour), outline=INK["outline"])
            segment = scene.arm_segment(world, rover, bodies)
            if segment is not None:
                draw.line(view([segment[0][:2], segment[1][:2]]), fill=_rgb(scene.COLOURS["arm"]), width=4)
            _draw_rover_label(draw, view, rover, bodies, rovers[rover], small)
        k = bisect.bisect_right(state_times, frame_time) - 1
        _draw_key(draw, view, small)
        draw.rectangle([0, 0, WIDTH, BANNER], fill=INK["white"])
        draw.text((10, 6), f"t = {frame_time * 1e-6:6.1f} s (simulated)", fill=INK["black"], font=big)
        if k >= 0:
            s = states[k][1]
            headline = f"{s.mission_step}  {s.fsm_state}" + (f"  -> {s.outcome}" if s.outcome else "")
            draw.text((300, 6), headline, fill=INK["headline"], font=big)
            detail = s.last_action or s.message
            draw.text((10, 36), detail[:130], fill=INK["detail"], font=small)
        frames.append(image.quantize(palette=palette, dither=Image.Dither.NONE))
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=frame_ms, loop=0, optimize=False)
    return out
