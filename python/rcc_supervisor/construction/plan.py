"""The whole build's plan: for each beam in build order, the carry from its stored beam to its
wall's approach and the way back to the next stored beam's storage start, with each route's
least clearance. What lies between (the storage alignment and grasp, phases 1 and 2, the place
and the vision check) is the mission's (mission/sequence.py), driven by fiducials, not by the map.
"""

from __future__ import annotations

from dataclasses import dataclass

from .clearance import Closest, obstacles, route_clearance
from .order import BeamTask, build_order
from .route import Router, Step, plan_summary
from .site_map import SiteMap


@dataclass(frozen=True)
class BeamPlan:
    task: BeamTask
    carry: list[Step]
    back: list[Step]
    carry_clearance: Closest
    back_clearance: Closest


def plan_build(site: SiteMap, settings: dict, beams: int | None = None, router: Router | None = None,
               check: bool = True) -> list[BeamPlan]:
    """The plan of the first `beams` beams; clearances against the walls, the supports and the
    beams still stored (the carry's own beam excluded: it is the one carried)."""
    router = router or Router(site, settings)
    tasks = build_order(site, beams)
    plans = []
    for k, task in enumerate(tasks):
        nxt = tasks[k + 1].stored_index if k + 1 < len(tasks) else None
        carry, back = router.carry(task), router.back(task, nxt)
        left = range(task.stored_index + 1, site.stored_count)
        none = Closest(float("nan"), "", "", carry[0].start)
        plans.append(BeamPlan(task, carry, back,
                              route_clearance(carry, settings, obstacles(site, left)) if check else none,
                              route_clearance(back, settings, obstacles(site, left)) if check else none))
    return plans


def describe(plans: list[BeamPlan]) -> list[str]:
    lines = []
    for p in plans:
        t, c, b = p.task, plan_summary(p.carry), plan_summary(p.back)
        lines.append(f"beam {t.beam}: stored {t.stored_index} -> wall {t.wall} course {t.course} "
                     f"(offset {t.offset_step_m:+.2f} m); carry {c['drive_m']:.1f} m drive, {c['crab_m']:.1f} m crab, "
                     f"{c['turns']} turns, clearance {p.carry_clearance.clearance_m:.2f} m "
                     f"({p.carry_clearance.part} to {p.carry_clearance.obstacle}); back {b['drive_m']:.1f} m, "
                     f"{b['turns']} turns, clearance {p.back_clearance.clearance_m:.2f} m "
                     f"({p.back_clearance.part} to {p.back_clearance.obstacle})")
    return lines
