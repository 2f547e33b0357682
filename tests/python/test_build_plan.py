"""The build planner's geometric promises (python/rcc_supervisor/construction/), on the build site
(config/scenarios/build.toml): every wall and course exactly once, courses in order, offsets
alternating, and every route's clearance to the walls, the rack's supports and the stored beams
never below its stated margin, from the exact map and from maps surveyed 10 cm / 2° off.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from rcc_supervisor.alignment.actions import Crab, Drive, Turn
from rcc_supervisor.construction.clearance import obstacles, route_clearance
from rcc_supervisor.construction.order import build_order
from rcc_supervisor.construction.plan import plan_build
from rcc_supervisor.construction.route import ArmsTo, Router, wrap
from rcc_supervisor.construction.site_map import SiteMap
from rcc_supervisor.settings import load_settings

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "config" / "scenarios" / "build.toml"
MARGIN_M = 0.05        # the least clearance any route keeps (the rovers beside the rack's supports)
WALL_MARGIN_M = 0.5    # to the walls: the dead-reckoning budget of a leg round the structure


@pytest.fixture(scope="module")
def settings() -> dict:
    return load_settings([str(BUILD)]).values


@pytest.fixture(scope="module")
def site(settings) -> SiteMap:
    return SiteMap.from_settings(settings)


def test_every_wall_and_course_once_courses_in_order_offsets_alternate(site) -> None:
    tasks = build_order(site)
    assert len(tasks) == 8
    assert sorted((t.wall, t.course) for t in tasks) == [(w, c) for w in range(4) for c in (1, 2)]
    courses = [t.course for t in tasks]
    assert courses == sorted(courses), "a course starts only when the one below is complete"
    assert [t.stored_index for t in tasks] == list(range(8))
    offset = site.lateral_offset_m
    for t in tasks:
        assert t.offset_step_m == pytest.approx(offset if t.course % 2 == 1 else -offset)


def test_slots_sit_on_the_walls_of_the_world(site, settings) -> None:
    from rcc_supervisor import _core
    world = _core.make_world(_core.load_config([str(BUILD)], []))
    front = world.structure_slot_pose(1).position_m
    x, y, _ = site.slot(0, 1)
    assert (x, y) == pytest.approx((front[0], front[1]), abs=1e-9)
    # course 1 on wall 1 (right, y < 0) runs along x, offset along the wall's own +y: the front
    # wall's +y turned 90° counter-clockwise, world -x
    x1, y1, _ = site.slot(1, 1)
    assert y1 == pytest.approx(settings["world"]["structure"]["y_m"] - site.side_m / 2)
    assert x1 - settings["world"]["structure"]["x_m"] == pytest.approx(-site.lateral_offset_m)


def test_beams_beyond_the_rack_or_the_plan_are_refused(site) -> None:
    with pytest.raises(ValueError, match="1..8"):
        build_order(site, 9)
    with pytest.raises(ValueError, match="rack holds 2"):
        build_order(SiteMap.from_settings(load_settings([]).values), 3)


def _pose_after(steps, router):
    return steps[-1].end


def test_routes_end_where_they_promise(site, settings) -> None:
    router = Router(site, settings)
    for plan in plan_build(site, settings, check=False):
        a = router.approach(plan.task.wall)
        end = plan.carry[-1].end
        assert (end.x_m, end.y_m) == pytest.approx((a.x_m, a.y_m), abs=1e-9)
        assert wrap(end.heading_rad - plan.task.heading_rad) == pytest.approx(0.0, abs=1e-9)
        assert plan.carry[0].start.x_m == pytest.approx(router.grasp_pose(plan.task.stored_index).x_m)
        assert any(isinstance(s.action, ArmsTo) for s in plan.carry)
        assert all(s.carrying for s in plan.carry) and not any(s.carrying for s in plan.back)
        for step in plan.carry + plan.back:  # each motion moves the pose it says
            a_ = step.action
            moved = math.hypot(step.end.x_m - step.start.x_m, step.end.y_m - step.start.y_m)
            if isinstance(a_, (Drive, Crab)):
                assert moved == pytest.approx(abs(a_.distance_m))
            if isinstance(a_, Turn):
                assert moved == 0.0 and abs(a_.angle_rad) <= math.pi


@pytest.mark.parametrize("survey_seed", [None, 1, 2, 3])
def test_every_route_keeps_its_clearance(site, settings, survey_seed) -> None:
    belief = site if survey_seed is None else site.surveyed(survey_seed)
    for plan in plan_build(belief, settings):
        for which, closest in (("carry", plan.carry_clearance), ("back", plan.back_clearance)):
            assert closest.clearance_m >= MARGIN_M, (plan.task, which, closest)
        walls_only = [o for o in obstacles(belief, []) if o.name.startswith("wall")]
        for route in (plan.carry, plan.back):
            assert route_clearance(route, settings, walls_only).clearance_m >= WALL_MARGIN_M


def test_the_clearance_check_sees_a_route_through_a_wall(site, settings) -> None:
    """A route that drives straight from the front wall's approach through the structure comes
    out at 0 clearance: the check is not vacuous."""
    router = Router(site, settings)
    a = router.approach(0)
    steps = []
    router._legs(steps, a, [(a.x_m + 5.0, a.y_m)], carrying=True, lift=0.0)
    assert route_clearance(steps, settings, obstacles(site, [])).clearance_m == 0.0


def test_survey_error_is_bounded_and_seeded(site) -> None:
    for seed in range(20):
        m = site.surveyed(seed)
        for true, seen in ((site.storage, m.storage), (site.structure, m.structure)):
            assert abs(seen.x_m - true.x_m) <= 0.10 and abs(seen.y_m - true.y_m) <= 0.10
            assert abs(seen.yaw_rad - true.yaw_rad) <= math.radians(2.0)
    assert site.surveyed(5) == site.surveyed(5) and site.surveyed(5) != site.surveyed(6)
    with pytest.raises(ValueError, match=">= 0"):
        site.surveyed(1, position_error_m=-0.1)


def test_over_the_rack_the_arms_need_the_lift(site, settings) -> None:
    """In the carry pose the arm links ride 5 mm above the stored beams, inside the 2 cm vertical
    margin: a carry over the rack without the mission's lift touches the next stored beam."""
    from dataclasses import replace

    from rcc_supervisor.construction.route import RouteParams
    task = build_order(site)[0]
    lifted = Router(site, settings)
    flat = Router(site, settings, replace(RouteParams.from_settings(settings), lift_m=0.0))
    left = obstacles(site, range(1, site.stored_count))
    assert route_clearance(lifted.carry(task), settings, left).clearance_m >= MARGIN_M
    closest = route_clearance(flat.carry(task), settings, left)
    assert closest.clearance_m == 0.0 and closest.obstacle.startswith("stored")
