"""The plan's top-down map: the walls (to the planned top course), the rack's supports and stored
beams, and every route of the build, carries solid and returns dotted, the team's footprint drawn
at each turn, one colour per beam (none a rover's); from the site map's belief (the truth too
when given, in grey)."""

from __future__ import annotations

from pathlib import Path

from .. import figure_style
from .clearance import obstacles, placed
from .footprint import team_parts
from .plan import BeamPlan
from .route import ArmsTo, Turn
from .site_map import SiteMap


def draw_plan(plans: list[BeamPlan], site: SiteMap, settings: dict, out: Path, truth: SiteMap | None = None) -> Path:
    plt = figure_style.pyplot()
    fig, ax = plt.subplots(figsize=(11, 6.5), layout="constrained")
    for m, colour in ((truth, "0.75"), (site, "k")):
        if m is None:
            continue
        for ob in obstacles(m, range(m.stored_count)):
            xs, ys = ob.shape.exterior.xy
            ax.fill(xs, ys, color=colour, lw=0)
    colours = plt.get_cmap("Dark2")   # eight beams, eight colours, none a rover's (blue, red)
    for k, p in enumerate(plans):
        c = colours(k % 8)
        for route, style in ((p.carry, "-"), (p.back, ":")):
            xs = [route[0].start.x_m] + [s.end.x_m for s in route]
            ys = [route[0].start.y_m] + [s.end.y_m for s in route]
            ax.plot(xs, ys, style, color=c, lw=1.2,
                    label=f"beam {p.task.beam}: wall {p.task.wall}, course {p.task.course}" if style == "-" else None)
            for s in route:
                if isinstance(s.action, Turn):
                    for part in team_parts(settings, carrying=s.carrying):
                        for pose in (s.start, s.end):
                            xs_, ys_ = placed(part, pose).exterior.xy
                            ax.plot(xs_, ys_, color=c, lw=0.3)
                elif isinstance(s.action, ArmsTo):
                    ax.plot(s.start.x_m, s.start.y_m, "o", color=c, ms=3)
    ax.set_aspect("equal")
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")
    ax.set_title("build plan: carries (solid), returns (dotted), footprints at each turn")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8, frameon=False,
              title="beam: wall, course")
    return figure_style.save(plt, fig, out, tight=True)
