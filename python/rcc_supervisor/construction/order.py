"""The build order and each beam's target.

Order: course by course from the first unbuilt one (a course's cones seat in the holes of the
course below on the same wall, so a wall's course c + 1 waits for its course c), and within a
course the walls nearest the rack first: front (0), right (1), left (3), back (2). The corners
stay open (side_m > the beam), so a placed beam never stands in another wall's approach, which
lies outside that wall; the walls near the rack come first so that the routes to the far walls
are the ones that grow, and the back wall's route is the longest once, per course.

Target: the beam of `course` on `wall` sits at the course's lateral offset along its wall
(lateral_offset_m on odd courses, 0 on even ones: Fig. 1's alternate offsets), its cones in the
holes of the beam below; `offset_step_m` is that offset relative to the course below, the
quantity phase 2 aligns to (+lateral_offset_m, then −lateral_offset_m, alternately).
"""

from __future__ import annotations

from dataclasses import dataclass

from .site_map import SiteMap

WALL_ORDER = (0, 1, 3, 2)
COURSES_PER_BUILD = 2


@dataclass(frozen=True)
class BeamTask:
    beam: int                # 1-based, in build order
    stored_index: int        # which stored beam (0 = nearest the rack's -x end)
    wall: int
    course: int
    offset_step_m: float     # the course's offset along its wall relative to the course below
    slot: tuple[float, float, float]  # (x, y, z) seated, in the site map's belief
    heading_rad: float       # the team's heading facing the wall from outside


def build_order(site: SiteMap, beams: int | None = None) -> list[BeamTask]:
    """The first `beams` tasks (default: COURSES_PER_BUILD courses on all four walls)."""
    planned = COURSES_PER_BUILD * len(WALL_ORDER)
    n = planned if beams is None else beams
    if not 1 <= n <= planned:
        raise ValueError(f"--beams {n}: a build places 1..{planned} beams ({COURSES_PER_BUILD} courses on 4 walls)")
    if n > site.stored_count:
        raise ValueError(f"--beams {n}: the rack holds {site.stored_count} (world.storage.count)")
    if site.courses_built < 1:
        raise ValueError("world.structure.courses_built = 0: the build stacks on a standing first course")
    tasks = []
    for k in range(n):
        course = site.courses_built + k // len(WALL_ORDER)
        wall = WALL_ORDER[k % len(WALL_ORDER)]
        step = site.course_offset_m(course) - site.course_offset_m(course - 1)
        tasks.append(BeamTask(beam=k + 1, stored_index=k, wall=wall, course=course, offset_step_m=step,
                              slot=site.slot(wall, course), heading_rad=site.wall_heading_rad(wall)))
    return tasks
