"""The build's pictures, from what the run recorded (summary.json's trace, placed beams and
site_truth, all SIM_TRUTH, report only), not from the LCM log (a whole build's log is hundreds of
MB). The rack and the walls stand where the truth had them (site_as_built), which is the site
map only when the world stands its site exactly at the map:

  build_topdown.png    every path the two rovers took, beam by beam, over the site (walls,
                       rack, the beams placed, coloured by course), on axes in metres
  build_structure.png  the finished structure from above and in 3D (z stretched to Z_BOX of
                       the width, the factor in the title): course 0 as built, the placed beams where the truth has
                       them, seated or not
Each course has one colour (COURSE_COLOURS), none a rover's; each figure has a key to them.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from .. import figure_style as style
from .clearance import obstacles
from .site_map import Landmark, SiteMap

Z_BOX = 0.25   # the 3D view's height, a fraction of its width (heights are stretched up to it)
# One colour per course, none a rover's (figure_style: SRR blue, SRR2K red).
COURSE_COLOURS = {0: "0.55", 1: "tab:purple", 2: "tab:olive"}


def _course_handles(placed_courses: set[int]) -> list:
    """The key's entries for the courses drawn: course 0 standing, then each placed course."""
    from matplotlib.patches import Patch

    return [Patch(color=COURSE_COLOURS[c], label=f"course {c}" + (" (standing)" if c == 0 else " (placed)"))
            for c in sorted({0} | placed_courses) if c in COURSE_COLOURS]


def _beam_outline(x: float, y: float, yaw: float, length: float, width: float):
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(-width / 2, -length / 2), (width / 2, -length / 2), (width / 2, length / 2), (-width / 2, length / 2)]
    pts = [(x + c * a - s * b, y + s * a + c * b) for a, b in corners]
    return [p[0] for p in pts] + [pts[0][0]], [p[1] for p in pts] + [pts[0][1]]


def site_as_built(summary: dict, settings: dict) -> SiteMap:
    """The site map with the rack and the structure where the run's truth had them (summary's
    `site_truth`); each one truth did not give stays at the map."""
    site = SiteMap.from_settings(settings)
    truth = summary.get("site_truth") or {}
    stands = {k: Landmark(float(p["x_m"]), float(p["y_m"]), float(p["yaw_rad"])) for k, p in truth.items()
              if k in ("storage", "structure")}
    return replace(site, **stands)


def _walls(site: SiteMap) -> list[dict]:
    """Course 0 of the four walls, as `site` stands them."""
    out = []
    for wall in range(4):
        x, y, _z = site.slot(wall, 0)
        out.append({"x_m": x, "y_m": y, "yaw_rad": site.wall_heading_rad(wall), "course": 0, "seated": True})
    return out


def _course(beam: dict, settings: dict) -> int:
    structure = settings["world"]["structure"]
    h = settings["world"]["beam"]["height_m"]
    return max(0, round(beam["z_m"] / h - 0.5)) if "z_m" in beam else structure["courses_built"]


def draw_topdown(summary: dict, settings: dict, out: Path) -> Path:
    plt = style.pyplot()
    from matplotlib.patches import Patch

    beam = settings["world"]["beam"]
    site = site_as_built(summary, settings)
    fig, ax = plt.subplots(figsize=(11, 6.5), layout="constrained")
    for ob in obstacles(site, range(site.stored_count)):
        xs, ys = ob.shape.exterior.xy
        ax.fill(xs, ys, color="0.85", lw=0)
    courses = set()
    for b in _walls(site) + summary.get("placed_poses", []):
        course = b.get("course", _course(b, settings))
        courses.add(course)
        xs, ys = _beam_outline(b["x_m"], b["y_m"], b["yaw_rad"], beam["length_m"], beam["width_m"])
        ax.fill(xs, ys, color=COURSE_COLOURS.get(course, "k"), alpha=0.9, lw=0)
    trace = summary.get("trace", [])
    for rover, (ix, iy) in (("srr", (2, 3)), ("srr2k", (4, 5))):
        ax.plot([p[ix] for p in trace], [p[iy] for p in trace], "-", lw=0.6, color=style.rover_colour(rover),
                label=f"{style.ROVER_LABELS[rover]} chassis path")
    rovers = ax.get_legend_handles_labels()[0]
    ax.set_aspect("equal")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    st = summary["structure"]
    ax.set_title(f"the build (SIM_TRUTH): {st['placed']} of {st['planned']} beams placed, the rovers' paths")
    ax.legend(handles=rovers + _course_handles(courses - {0}) + [Patch(color="0.85", label="rack supports")],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8, frameon=False)
    return style.save(plt, fig, out, tight=True)


def draw_structure(summary: dict, settings: dict, out: Path) -> Path:
    plt = style.pyplot()

    b = settings["world"]["beam"]
    L, W, H = b["length_m"], b["width_m"], b["height_m"]
    site = site_as_built(summary, settings)
    beams = [{**w, "z_m": H / 2} for w in _walls(site)]
    beams += [{**p, "course": _course(p, settings)} for p in summary.get("placed_poses", [])]
    fig = plt.figure(figsize=(12, 5.5), layout="constrained")
    top = fig.add_subplot(1, 2, 1)
    iso = fig.add_subplot(1, 2, 2, projection="3d")
    for beam in beams:
        _draw_beam(top, iso, beam, L, W, H)
    s = site.structure
    half = site.side_m / 2 + L / 2 + 0.2
    for axis in (top, iso):
        axis.set_xlim(s.x_m - half, s.x_m + half)
        axis.set_ylim(s.y_m - half, s.y_m + half)
        axis.set_xlabel("world x (m)")
        axis.set_ylabel("world y (m)")
    top.set_aspect("equal")
    top.set_title("from above (SIM_TRUTH)")
    height = H * (max([beam["course"] for beam in beams]) + 1) + 0.1
    stretch = max(1.0, Z_BOX * 2 * half / height)   # z drawn this many times its scale, never flat
    iso.set_zlim(0, height)
    iso.set_zticks([0, round(height / 2, 2), round(height, 2)])
    iso.set_box_aspect((2 * half, 2 * half, height * stretch))
    iso.set_zlabel("z (m)", labelpad=6)
    iso.set_title(f"in 3D, z stretched ×{stretch:.0f} (faint: not seated)")
    iso.view_init(elev=28, azim=-135)
    fig.legend(handles=_course_handles({beam["course"] for beam in beams} - {0}), loc="outside right upper",
               fontsize=8, frameon=False)
    st = summary["structure"]
    fig.suptitle(f"the structure: {st['placed']} of {st['planned']} beams placed, {st.get('seated_by_truth', 0)} seated by truth")
    return style.save(plt, fig, out)


def _draw_beam(top, iso, beam: dict, L: float, W: float, H: float) -> None:
    """One beam in its course's colour: its outline from above, and its box in 3D (faint when not seated)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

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
