"""The alignment state machine (Fig. 2): one decision per iteration, from both rovers' views.

    near beam out -> SEARCH back: among parallel stored beams a view more than half the spacing
                     farther than the last view and drive predict is the next beam (the near
                     one left the bottom of the view): set aside; when neither rover is left
                     seeing, back search_step_m and look again (counted as a search step)
    neither sees  -> SEARCH: drive forward search_step_m (at most search_budget_steps in a row;
                     the "previous" procedure of §4.2 has no such recovery: alignment failure)
    one sees      -> COARSE: from that rover alone, crab D_y and drive D_x (Eq. 1) for the whole
                     team, then turn A = -atan2(ΔX_T, ΔY_T) (Eq. 2) from its local heading
                     ("previous": a fixed angle toward it)
    both see      -> FINE: if every correction is within tolerance_m (or the target's own
                     tolerance: phase 1's, seen from 1.4 m), ALIGNED (the phase ends).
                     Free rovers (no beam between the grippers, AlignmentTarget.free_rovers:
                     the storage) each align by themselves, open loop: first each turns about
                     its own centre by its own Eq. 2 angle, where that swings its gripper by
                     min_motion_m or more (independent turns); once both are square, each
                     crabs its own D_y and drives its own D_x (independent crabs and drives).
                     A team crab by the average would leave the spacing, and a team turn the
                     two headings' difference, which the drive to the storage makes
                     (docs/alignment.md) and which a carried drive turns into wrist torque.
                     Eq. 2 angles more than max_heading_difference_rad apart fail the phase
                     (a camera is off: an approach in formation leaves less).
                     With a beam held, each rover's D_y is read along the team's heading, the
                     mean of both chassis' Eq. 2 yaws (geometry.in_team_heading: the beam carries
                     both along one line, so a chassis twisted against the other under it is not
                     a lateral miss); crab the average D_y; then, if the turn is under min_turn_rad, each
                     rover drives its own D_x (independent drives, open loop) - when the shared
                     part is longer than max_open_loop_drive_m the team drives it in formation
                     first (velocity control), then each rover the < 3 cm rest;
                     otherwise the team drives the
                     shortest D_x (never overshooting) and turns A = atan2(ΔX, ΔY_G) (Eq. 3) -
                     except right after a COARSE step, whose turn was planned from local angles:
                     then A is the average of both rovers' Eq. 2 angles.
                     With a carried beam (AlignmentTarget.carries_beam: phase 2) the tolerance is
                     judged on each rover's D_x and the two D_y's average, where the rigid beam's
                     ends go; their difference (the formation's spacing error, taken up by the
                     wrists' slides) must be within max_spacing_error_m, or the phase fails.
    max_iterations COARSE/FINE decisions without ALIGNED -> alignment failure (no convergence).
    A FINE step beyond tolerance whose every motion is under min_motion_m fails at once (observing
    again would see the same); an average crab under min_motion_m is made as a min_motion_m crab
    when that lowers the largest correction.

The leader selects every action (§3.2.1: data is shared, the leader decides and sends): the
decision names the current leader, which may change between decisions (roles change at run time).
Pure: no I/O and no clock; the mission executes the actions and observes again.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

from .actions import Action, Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, Turn, describe_actions
from .geometry import (ROVERS, AlignmentTarget, TeamGeometry, beam_lateral_error_m, correction, eq2_turn_rad,
                       eq3_turn_rad, in_team_heading, shortest_drive_m, spacing_error_m)
from .params import AlignmentParams
from .view import RoverView


class State(str, enum.Enum):
    SEARCH = "SEARCH"
    COARSE = "COARSE"
    FINE = "FINE"
    ALIGNED = "ALIGNED"
    FAILED = "FAILED"


class Procedure(str, enum.Enum):
    DESCRIBED = "described"   # §3.2.1 as described
    PREVIOUS = "previous"     # §4.2's earlier procedure: no search recovery, fixed coarse turn


@dataclass(frozen=True)
class Decision:
    state: State
    phase: int
    iteration: int
    search_steps: int
    leader: str
    actions: tuple[Action, ...]
    reason: str
    views: dict[str, RoverView] = field(default_factory=dict)
    corrections: dict[str, tuple[float, float]] = field(default_factory=dict)

    @property
    def aligned(self) -> bool:
        return self.state is State.ALIGNED

    @property
    def failed(self) -> bool:
        return self.state is State.FAILED

    def describe(self) -> str:
        return f"{self.state.value}: {describe_actions(self.actions)} ({self.reason})"


class AlignmentMachine:
    def __init__(self, params: AlignmentParams, team: TeamGeometry, target: AlignmentTarget,
                 phase: int = 1, procedure: Procedure = Procedure.DESCRIBED):
        self.params = params
        self.team = team
        self.target = target
        self.phase = phase
        self.procedure = Procedure(procedure)
        self.iteration = 0
        self.search_steps = 0
        self._after_local_turn = False  # the last step was COARSE: its turn came from local angles
        self.last: Decision | None = None
        self._predicted_range: dict[str, float] = {}  # each rover's D_x expected at the next view
        self._gated: dict[str, float] = {}            # rovers whose view the gate set aside, their expected D_x

    # ------------------------------------------------------------------------------------------
    def decide(self, views: dict[str, RoverView], leader: str) -> Decision:
        if leader not in ROVERS:
            raise ValueError(f"leader = {leader!r}: accepted one of {ROVERS}")
        missing = [r for r in ROVERS if r not in views]
        if missing:
            raise ValueError(f"no view of {missing}: the leader decides from both rovers' observations")
        if self.last is not None and (self.last.aligned or self.last.failed):
            raise RuntimeError(f"the alignment already ended ({self.last.state.value}); start a new one")
        views, edge = self._near_beam_gate(views)
        views = self._one_beam(views)
        seeing = [r for r in ROVERS if views[r].sees]
        if not seeing and edge:
            decision = self._back_into_view(views, leader)
        elif not seeing:
            decision = self._search(views, leader)
        else:
            self.search_steps = 0
            if len(seeing) == 2:
                decision = self._fine(views, leader)
            else:
                decision = self._coarse(views, leader, seeing[0])
        self.last = decision
        self._predict_ranges(decision)
        return decision

    def _near_beam_gate(self, views: dict[str, RoverView]) -> tuple[dict[str, RoverView], bool]:
        """Among parallel stored beams (same_beam_range_m set) each rover's D_x is predicted from
        its last view and the drive since; a view more than same_beam_range_m farther than that is
        the next beam: the near one has left the bottom of the view (the cameras see a stored beam
        from about 0.5 m, its grasp range: campaign seed 10101, trial 6, a rover 4 cm short of the
        grasp saw the beam behind it and the team drove on to that one). Such a view is set aside
        ("not visible", with the reason); the second value says whether any was."""
        limit = self.target.same_beam_range_m
        self._gated = {}
        if limit is None or not self._predicted_range:
            return views, False
        out, edge = dict(views), False
        for r, expected in self._predicted_range.items():
            if not views[r].sees:
                continue
            seen = correction(views[r], self.team.rovers[r], self.target)[0]
            if seen - expected > limit:
                edge = True
                self._gated[r] = expected
                out[r] = RoverView.blind(r, f"sees a {self.target.name} beam {(seen - expected) * 100:.0f} cm "
                                            f"farther than its last view and drive predict: the near beam "
                                            f"left the bottom of the view, the next one set aside")
        return out, edge

    def _predict_ranges(self, decision: Decision) -> None:
        """Each seeing rover's D_x after this decision's drives (turns and crabs move it by
        millimetres: within the gate's half spacing)."""
        drive = {r: 0.0 for r in ROVERS}
        for a in decision.actions:
            if isinstance(a, Drive):
                drive = {r: d + a.distance_m for r, d in drive.items()}
            elif isinstance(a, IndependentDrive):
                drive["srr"] += a.srr_distance_m
                drive["srr2k"] += a.srr2k_distance_m
        seen = {r: correction(v, self.team.rovers[r], self.target)[0]
                for r, v in decision.views.items() if v.sees}
        self._predicted_range = {r: x - drive[r] for r, x in {**self._gated, **seen}.items()}

    def _back_into_view(self, views, leader) -> Decision:
        """Both rovers' near beam left the bottom of the view: back up search_step_m and look
        again (a search step, counted in its budget)."""
        if self.search_steps >= self.params.search_budget_steps:
            return self._fail(leader, f"the near {self.target.name} beam stays below the view after "
                              f"{self.search_steps} steps back", views)
        self.search_steps += 1
        return self._make(State.SEARCH, leader, [Drive(-self.params.search_step_m)],
                          f"the near {self.target.name} beam left the bottom of both views: back "
                          f"{self.params.search_step_m * 100:.0f} cm and look again", views)

    def _one_beam(self, views: dict[str, RoverView]) -> dict[str, RoverView]:
        """Both rovers must see the same beam. Among parallel stored beams a rover whose nearer
        beam is not in view fits the next one: its range error then differs from its partner's
        by about the beams' spacing, and a team turn by Eq. 3 from that yawed the team by
        ~13° against the beam (docs/alignment.md). The farther view is set aside ("not visible", with the reason)."""
        limit = self.target.same_beam_range_m
        if limit is None or not all(views[r].sees for r in ROVERS):
            return views
        ranges = {r: correction(views[r], self.team.rovers[r], self.target)[0] for r in ROVERS}  # D_x
        farther, nearer = sorted(ROVERS, key=lambda r: ranges[r], reverse=True)
        difference = ranges[farther] - ranges[nearer]
        if difference <= limit:
            return views
        reason = (f"sees a {self.target.name} beam {difference * 100:.0f} cm farther than {nearer}'s "
                  f"(more than {limit * 100:.0f} cm): another beam, set aside")
        return {**views, farther: RoverView.blind(farther, reason)}

    # ------------------------------------------------------------------------------------------
    def _make(self, state, leader, actions, reason, views, corrections=None) -> Decision:
        return Decision(state, self.phase, self.iteration, self.search_steps, leader, tuple(actions),
                        reason, dict(views), dict(corrections or {}))

    def _fail(self, leader, reason, views, corrections=None) -> Decision:
        return self._make(State.FAILED, leader, (), reason, views, corrections)

    def _over_iteration_budget(self) -> bool:
        return self.iteration >= self.params.max_iterations

    def _movement(self, distance_m: float) -> bool:
        return abs(distance_m) >= self.params.min_motion_m

    def _search(self, views, leader) -> Decision:
        self._after_local_turn = False
        if self.procedure is Procedure.PREVIOUS:
            return self._fail(leader, "both rovers lost sight of the target; the previous procedure "
                              "has no autonomous recovery (operator needed)", views)
        if self.search_steps >= self.params.search_budget_steps:
            return self._fail(leader, f"neither rover sees the target after {self.search_steps} search "
                              f"steps of {self.params.search_step_m * 100:.0f} cm (search budget spent)",
                              views)
        self.search_steps += 1
        return self._make(State.SEARCH, leader, [Drive(self.params.search_step_m)],
                          f"neither rover sees the target: search step {self.search_steps} of "
                          f"{self.params.search_budget_steps}, forward {self.params.search_step_m * 100:.0f} cm",
                          views)

    def _coarse(self, views, leader, observer: str) -> Decision:
        d_x, d_y = correction(views[observer], self.team.rovers[observer], self.target)
        corrections = {observer: (d_x, d_y)}
        if self._over_iteration_budget():
            return self._fail(leader, f"no convergence in {self.iteration} iterations (only {observer} "
                              "sees the target)", views, corrections)
        self.iteration += 1
        local = eq2_turn_rad(views[observer])
        if self.procedure is Procedure.PREVIOUS:
            turn = math.copysign(self.params.previous_fixed_turn_rad, local) if abs(local) >= self.params.min_turn_rad else 0.0
            turn_rule = "fixed angle toward the local heading (previous procedure)"
        else:
            turn = local
            turn_rule = "Eq. 2 from its local heading"
        actions: list[Action] = []
        if self._movement(d_y):
            actions.append(Crab(d_y))
        if self._movement(d_x):
            actions.append(Drive(d_x))
        if abs(turn) >= self.params.min_turn_rad:
            actions.append(Turn(turn))
        self._after_local_turn = True
        shared = "" if observer == leader else f", shared with the leader {leader}"
        reason = (f"only {observer} sees the target{shared}: team crab and drive by its Eq. 1 "
                  f"correction, turn by {turn_rule}; {leader} selects")
        if not actions:
            reason += f"; {observer} is within tolerance but the other rover cannot confirm"
        return self._make(State.COARSE, leader, actions, reason, views, corrections)

    def _goals(self, corrections: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
        """What the tolerance is judged on, per rover: its own (D_x, D_y); with a carried beam,
        (D_x, the beam's lateral error), since a rigid beam's ends go where the grippers'
        midpoint goes (AlignmentTarget.carries_beam)."""
        if not self.target.carries_beam:
            return corrections
        beam = beam_lateral_error_m(corrections)
        return {r: (corrections[r][0], beam) for r in ROVERS}

    def _spacing_report(self, corrections) -> str:
        left, right = self.team.left_rover, self.team.right_rover
        return (f"lateral corrections, {left} {corrections[left][1] * 1000:+.1f} mm and {right} "
                f"{corrections[right][1] * 1000:+.1f} mm, differ by "
                f"{abs(spacing_error_m(corrections, left, right)) * 1000:.1f} mm")

    def _fine(self, views, leader) -> Decision:
        corrections = {r: correction(views[r], self.team.rovers[r], self.target) for r in ROVERS}
        if not self.target.free_rovers:
            corrections = in_team_heading(views, self.team, corrections)
        goals = self._goals(corrections)
        worst = max(math.hypot(*goals[r]) for r in ROVERS)
        tolerance = self.params.tolerance_m if self.target.tolerance_m is None else self.target.tolerance_m
        spacing = abs(spacing_error_m(corrections, self.team.left_rover, self.team.right_rover))
        spacing_ok = not self.target.carries_beam or spacing <= self.params.max_spacing_error_m
        turns = {r: eq2_turn_rad(views[r]) for r in ROVERS} if self.target.free_rovers else None
        square = self._square(turns) if turns is not None else None
        square_ok = square is None or all(square.values())
        if worst <= tolerance and spacing_ok and square_ok:
            self._after_local_turn = False
            what = "the carried beam's ends" if self.target.carries_beam else "both rovers"
            return self._make(State.ALIGNED, leader, (), f"{what} within {tolerance * 100:.1f} cm "
                              f"(largest correction {worst * 1000:.1f} mm): phase {self.phase} done",
                              views, corrections)
        if worst <= tolerance and not spacing_ok:
            # The beam is in place; the spacing is the formation's, which no team motion changes.
            return self._fail(leader, f"formation spacing error: the beam is within {tolerance * 100:.1f} cm "
                              f"but the {self._spacing_report(corrections)}, more than the "
                              f"{self.params.max_spacing_error_m * 1000:.0f} mm the wrists' slides take up",
                              views, corrections)
        if self._over_iteration_budget():
            return self._fail(leader, f"no convergence in {self.iteration} iterations (largest "
                              f"correction {worst * 1000:.1f} mm)", views, corrections)
        self.iteration += 1
        if self.target.free_rovers:
            self._after_local_turn = False
            return self._fine_free(views, leader, corrections, worst, turns, square)
        left, right = self.team.left_rover, self.team.right_rover
        crab = self._fine_crab(goals, worst)
        if self._after_local_turn:
            turn = 0.5 * (eq2_turn_rad(views[left]) + eq2_turn_rad(views[right]))
            turn_rule = "the average of both local angles (Eq. 2), the step after a coarse turn"
        else:
            turn = eq3_turn_rad(corrections[left][0], corrections[right][0], self.team.grasp_spacing_m)
            turn_rule = "Eq. 3 from the range difference"
        self._after_local_turn = False
        actions: list[Action] = []
        if self._movement(crab):
            actions.append(Crab(crab))
        if abs(turn) < self.params.min_turn_rad:
            # A long shared range is a team drive under velocity control, then only the small
            # difference (under 1 deg of turn: < 3 cm) is driven open loop, independently.
            own = {r: corrections[r][0] for r in ROVERS}
            shared = shortest_drive_m([own[left], own[right]])
            if abs(shared) <= self.params.max_open_loop_drive_m:
                shared = 0.0
            if shared:
                actions.append(Drive(shared))
            rest = {r: own[r] - shared for r in ROVERS}
            if any(self._movement(d) for d in rest.values()):
                actions.append(IndependentDrive(rest["srr"], rest["srr2k"]))
            first = "drive the shorter range in formation, then " if shared else ""
            reason = (f"both see: crab the average lateral offset; turn by {turn_rule} is "
                      f"{math.degrees(turn):+.2f} deg, under {math.degrees(self.params.min_turn_rad):.0f} deg: "
                      f"{first}independent drives to each rover's Eq. 1 range; {leader} selects")
        else:
            drive = shortest_drive_m([corrections[left][0], corrections[right][0]])
            if self._movement(drive):
                actions.append(Drive(drive))
            actions.append(Turn(turn))
            reason = (f"both see: crab the average lateral offset, drive the shorter range (no "
                      f"overshoot), turn by {turn_rule}; {leader} selects")
        if not actions:
            # Observing again would see the same: fail now, and say why.
            return self._fail(leader, f"no convergence: no team motion reduces the largest correction "
                              f"({worst * 1000:.1f} mm; every motion it needs is under "
                              f"{self.params.min_motion_m * 1000:.0f} mm). The {self._spacing_report(corrections)}, "
                              "which no crab of the team removes",
                              views, corrections)
        return self._make(State.FINE, leader, actions, reason, views, corrections)

    def _square(self, turns: dict[str, float]) -> dict[str, bool]:
        """Per rover: its Eq. 2 angle A (`turns`) is not worth a turn of its own - a point turn by
        A swings the gripper, arm reach ahead of the chassis centre, by reach·A, under min_motion_m."""
        return {r: abs(turns[r]) * self.team.rovers[r].arm_reach_m < self.params.min_motion_m for r in ROVERS}

    def _fine_free(self, views, leader, corrections, worst: float, turns: dict[str, float],
                   square: dict[str, bool]) -> Decision:
        """A FINE step of free rovers (AlignmentTarget.free_rovers): each squares up by its own
        Eq. 2 angle first (observed again after), then crabs its own D_y and drives its own D_x.
        `turns`: each rover's Eq. 2 angle; `square`: _square(turns)."""
        apart = abs(turns["srr"] - turns["srr2k"])
        if apart > self.params.max_heading_difference_rad:
            # Each squaring up to its own view would grip the beam with the chassis this far apart.
            return self._fail(leader, f"heading disagreement: the two rovers' Eq. 2 angles to the beam, srr "
                              f"{math.degrees(turns['srr']):+.2f} deg and srr2k {math.degrees(turns['srr2k']):+.2f} deg, "
                              f"differ by {math.degrees(apart):.2f} deg, more than the "
                              f"{math.degrees(self.params.max_heading_difference_rad):.1f} deg an approach in "
                              "formation leaves: a camera is off, or they see different beams", views, corrections)
        if not all(square.values()):
            own = {r: 0.0 if square[r] else turns[r] for r in ROVERS}
            return self._make(State.FINE, leader, [IndependentTurn(own["srr"], own["srr2k"])],
                              f"both see, no beam between them: each rover turns about its own centre "
                              f"by its own Eq. 2 angle (where that swings its gripper by "
                              f"{self.params.min_motion_m * 1000:.0f} mm or more); {leader} selects",
                              views, corrections)
        actions: list[Action] = []
        crabs = {r: corrections[r][1] for r in ROVERS}
        drives = {r: corrections[r][0] for r in ROVERS}
        if any(self._movement(d) for d in crabs.values()):
            actions.append(IndependentCrab(crabs["srr"], crabs["srr2k"]))
        if any(self._movement(d) for d in drives.values()):
            actions.append(IndependentDrive(drives["srr"], drives["srr2k"]))
        if not actions:
            return self._fail(leader, f"no convergence: no motion reduces the largest correction "
                              f"({worst * 1000:.1f} mm; every motion it needs is under "
                              f"{self.params.min_motion_m * 1000:.0f} mm)", views, corrections)
        return self._make(State.FINE, leader, actions,
                          f"both see, both square, no beam between them: each rover crabs its own "
                          f"lateral offset and drives its own range (Eq. 1); {leader} selects",
                          views, corrections)

    def _fine_crab(self, goals, worst: float) -> float:
        """The team's crab: the average of both rovers' lateral corrections (Eq. 1). If that is under
        min_motion_m it is not driven, unless a crab of min_motion_m toward it lowers the largest
        correction judged (goals: _goals): when the two lateral corrections differ by nearly 2 cm
        (formation spacing, vision), their small average is the only motion that brings both
        within tolerance."""
        crab = 0.5 * sum(goals[r][1] for r in ROVERS)
        if crab == 0.0 or self._movement(crab):
            return crab
        nudged = math.copysign(self.params.min_motion_m, crab)
        after = max(math.hypot(goals[r][0], goals[r][1] - nudged) for r in ROVERS)
        return nudged if after < worst else crab
