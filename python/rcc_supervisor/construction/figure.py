"""The plan's top-down map: the walls (to the planned top course), the rack's supports and stored
beams, and every route of the build, carries solid and returns dashed, the team's footprint drawn
at each turn; from the site map's belief (the truth too when given, in grey)."""

from __future__ import annotations

from pathlib import Path

from .clearance import obstacles, placed
from .footprint import team_parts
from .plan import BeamPlan
from .route import ArmsTo, Turn
from .site_map import SiteMap


def draw_plan(plans: list[BeamPlan], site: SiteMap, settings: dict, out: Path, truth: SiteMap | None = None) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(11, 6.5))
    for m, colour in ((truth, "0.75"), (site, "k")):
        if m is None:
            continue
        for ob in obstacles(m, range(m.stored_count)):
            xs, ys = ob.shape.exterior.xy
            ax.fill(xs, ys, color=colour, lw=0)
    colours = plt.get_cmap("tab10")
    for k, p in enumerate(plans):
        c = colours(k % 10)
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
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("build plan: carries (solid), returns (dotted), footprints at each turn")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
