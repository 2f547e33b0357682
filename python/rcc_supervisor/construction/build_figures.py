"""The build's pictures, from what the run recorded (summary.json's trace and placed beams, both
SIM_TRUTH, report only), not from the LCM log (a whole build's log is hundreds of MB):

  build_topdown.png    every path the two rovers took, beam by beam, over the site (walls,
                       rack, the beams placed, coloured by course), with a scale in metres
  build_structure.png  the finished structure from above and in 3D: course 0 as built, the
                       placed beams where the truth has them, seated or not
"""

from __future__ import annotations

import math
from pathlib import Path

from ..figure_style import rover_colour
from .clearance import obstacles
from .site_map import SiteMap

COURSE_COLOURS = {0: "0.55", 1: "tab:blue", 2: "tab:green"}


def _beam_outline(x: float, y: float, yaw: float, length: float, width: float):
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(-width / 2, -length / 2), (width / 2, -length / 2), (width / 2, length / 2), (-width / 2, length / 2)]
    pts = [(x + c * a - s * b, y + s * a + c * b) for a, b in corners]
    return [p[0] for p in pts] + [pts[0][0]], [p[1] for p in pts] + [pts[0][1]]


def _walls(settings: dict) -> list[dict]:
    """Course 0 of the four walls (the world's layout)."""
    s = settings["world"]["structure"]
    out = []
    for wall in range(4):
        yaw = s["yaw_rad"] + wall * math.pi / 2
        c, si = math.cos(yaw), math.sin(yaw)
        lx = -s["side_m"] / 2
        out.append({"x_m": s["x_m"] + c * lx, "y_m": s["y_m"] + si * lx, "yaw_rad": yaw, "course": 0, "seated": True})
    return out


def _course(beam: dict, settings: dict) -> int:
    structure = settings["world"]["structure"]
    h = settings["world"]["beam"]["height_m"]
    return max(0, round(beam["z_m"] / h - 0.5)) if "z_m" in beam else structure["courses_built"]


def draw_topdown(summary: dict, settings: dict, out: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    beam = settings["world"]["beam"]
    site = SiteMap.from_settings(settings)
    fig, ax = plt.subplots(figsize=(11, 6.5))
    for ob in obstacles(site, range(site.stored_count)):
        xs, ys = ob.shape.exterior.xy
        ax.fill(xs, ys, color="0.85", lw=0)
    for b in _walls(settings) + summary.get("placed_poses", []):
        course = b.get("course", _course(b, settings))
        xs, ys = _beam_outline(b["x_m"], b["y_m"], b["yaw_rad"], beam["length_m"], beam["width_m"])
        ax.fill(xs, ys, color=COURSE_COLOURS.get(course, "k"), alpha=0.9, lw=0)
    trace = summary.get("trace", [])
    for rover, (ix, iy) in (("srr", (2, 3)), ("srr2k", (4, 5))):
        ax.plot([p[ix] for p in trace], [p[iy] for p in trace], "-", lw=0.6, color=rover_colour(rover),
                label=f"{rover} (chassis, truth)")
    for course, colour in COURSE_COLOURS.items():
        ax.fill([], [], color=colour, label=f"course {course}" + (" (standing)" if course == 0 else " (placed)"))
    ax.fill([], [], color="0.85", label="rack supports")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    st = summary["structure"]
    ax.set_title(f"the build: {st['placed']} of {st['planned']} beams placed, the rovers' paths (truth)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out


def draw_structure(summary: dict, settings: dict, out: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    b = settings["world"]["beam"]
    L, W, H = b["length_m"], b["width_m"], b["height_m"]
    beams = [{**w, "z_m": H / 2} for w in _walls(settings)]
    beams += [{**p, "course": _course(p, settings)} for p in summary.get("placed_poses", [])]
    fig = plt.figure(figsize=(12, 5.5))
    top = fig.add_subplot(1, 2, 1)
    iso = fig.add_subplot(1, 2, 2, projection="3d")
    for beam in beams:
        colour = COURSE_COLOURS.get(beam["course"], "k")
        xs, ys = _beam_outline(beam["x_m"], beam["y_m"], beam["yaw_rad"], L, W)
        top.fill(xs, ys, color=colour, alpha=0.85, ec="k", lw=0.4)
        z0, z1 = beam["z_m"] - H / 2, beam["z_m"] + H / 2
        base = list(zip(xs[:4], ys[:4]))
        faces = [[(x, y, z0) for x, y in base], [(x, y, z1) for x, y in base]]
        for i in range(4):
            (xa, ya), (xb, yb) = base[i], base[(i + 1) % 4]
            faces.append([(xa, ya, z0), (xb, yb, z0), (xb, yb, z1), (xa, ya, z1)])
        iso.add_collection3d(Poly3DCollection(faces, facecolor=colour, edgecolor="k", linewidths=0.3,
                                              alpha=0.9 if beam.get("seated", True) else 0.4))
    s = settings["world"]["structure"]
    half = s["side_m"] / 2 + L / 2 + 0.2
    top.set_xlim(s["x_m"] - half, s["x_m"] + half)
    top.set_ylim(s["y_m"] - half, s["y_m"] + half)
    top.set_aspect("equal")
    top.set_xlabel("x (m)")
    top.set_ylabel("y (m)")
    top.set_title("from above (truth)")
    iso.set_xlim(s["x_m"] - half, s["x_m"] + half)
    iso.set_ylim(s["y_m"] - half, s["y_m"] + half)
    iso.set_zlim(0, 2 * half)
    iso.set_xlabel("x (m)")
    iso.set_ylabel("y (m)")
    iso.set_zlabel("z (m)")
    iso.set_title("in 3D (course 0 grey, 1 blue, 2 green; faint: not seated)")
    iso.view_init(elev=28, azim=-135)
    st = summary["structure"]
    fig.suptitle(f"the structure: {st['placed']} of {st['planned']} beams placed, {st.get('seated_by_truth', 0)} seated by truth")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
