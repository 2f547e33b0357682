"""One mission on a link, from set-up to close: the runner behind `rcc run`, Table III's trials
(`rcc experiment table3` and its campaign) and the mission's campaign.

Contract:
  - MissionRun builds the mission's parts on a link that already answers: the truth monitor
    (SIM_TRUTH, report only), the state publisher (RCC_SUPERVISOR_STATE), the team client (the
    executive's commands, with the configuration's repeats, delay and speeds) and the Mission.
  - prepare(step) runs step(client) before the mission (a world reset, an initial placement); a
    MissionFailure there ends the run before the mission starts (the result has no record).
  - fly(steps) runs the steps (the whole single-beam mission, or alignment, placement and the
    vision check); a MissionFailure becomes the outcome, by kind, with its reason. Anything else
    (an interrupt, a bug) propagates: the caller decides, and end() records its outcome.
  - close() reads the result (the commands' counts, the seated beams by truth, the record) and
    unsubscribes the truth monitor and the client (one it made; a client passed in is the
    caller's): the link outlives the run.
  - run_mission does all of it for a caller with nothing between the steps (the campaigns, Table III).
Nothing here stops the rovers, writes files or prints: the callers do what they need of that.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Callable

from ..alignment import Procedure
from ..executive_link import ExecutiveLink, ExecutiveLost
from .outcome import ERROR, SUCCESS, MissionFailure
from .sequence import Mission, MissionRecord
from .state_publisher import StatePublisher
from .team_client import TeamClient
from .truth import TruthMonitor

SEATED = "beam placed, seated by the vision check"   # the reason of a success
SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "single_beam.toml"


def scenario_path(name: str = "single_beam") -> Path:
    """A scenario file (default the mission's: the team in front of the storage without a beam;
    "build": the build site): in the source tree's config/scenarios, or installed beside the
    package (rcc_supervisor/scenarios)."""
    source = Path(__file__).resolve().parents[3] / "config" / "scenarios" / f"{name}.toml"
    return source if source.exists() else SCENARIO.with_name(f"{name}.toml")


def quiet(_line: str) -> None:
    """A progress sink that keeps nothing (campaigns and Table III print no decisions)."""


class Steps(Enum):
    """Which of the mission's steps a run takes (mission/sequence.py)."""

    SINGLE_BEAM = "single_beam"            # storage, grasp, transport, phases 1 and 2, place, verify, depart
    PLACE_AND_VERIFY = "place_and_verify"  # from a team holding a beam: phases 1 and 2, place, verify

    def take(self, mission: Mission) -> MissionRecord:
        if self is Steps.SINGLE_BEAM:
            return mission.run_single_beam()
        return mission.place_and_verify()


@dataclass(frozen=True)
class MissionResult:
    """How one run ended and what it measured."""

    outcome: str                        # SUCCESS or a failure kind (mission/outcome.py)
    reason: str
    executive_lost: bool                # the failure's cause: the executive exited or fell silent
    iterations: dict[str, int]          # alignment iterations per step (storage, phase1, phase2)
    alignment_error_m: dict[str, float]  # per rover, SIM_TRUTH's, before the beam is lowered; {} if never
    lost_sight_of_both: bool
    simulated_s: float                  # simulated time of all the answered commands
    seated_by_truth: bool               # SIM_TRUTH shows a placed beam seated
    commands: dict[str, float]          # sent, acknowledged, accepted, answered, simulated_s
    record: MissionRecord | None        # None: the set-up failed and the mission never started
    # Per step: each rover's largest |T_Z| (N·m) and |F_Y| (N) of its averaged wrench, [SRR, SRR2K],
    # and the step's leader (TeamClient.peaks, the executive's motion results).
    peaks: dict[str, dict] = field(default_factory=dict)

    def leader_peak_torque_z_nm(self, step: str) -> float | None:
        """The step's leader's largest |T_Z|; None when the step never ran."""
        entry = self.peaks.get(step)
        if not entry or entry.get("leader") not in ("srr", "srr2k"):
            return None
        return entry["torque_z_nm"][0 if entry["leader"] == "srr" else 1]

    @property
    def total_iterations(self) -> int:
        return sum(self.iterations.values())


class MissionRun:
    """One mission's parts on `link`, its outcome as it stands (ERROR with no reason until fly or
    end sets it) and, at close, its result."""

    def __init__(self, link: ExecutiveLink, settings: dict, procedure: Procedure, *,
                 observe_images: int = 0, progress: Callable[[str], None] = print,
                 client: TeamClient | None = None):
        self.link = link
        self.truth = TruthMonitor(link.lc, link.inbox)
        self.publisher = StatePublisher(link)
        self._own_client = client is None   # a client passed in belongs to the caller (close keeps it)
        self.client = client or TeamClient.from_settings(link, settings, observe_images=observe_images)
        self.mission = Mission(self.client, settings, self.truth, self.publisher, Procedure(procedure),
                               progress=progress)
        self.started = False
        self.outcome, self.reason, self.executive_lost = ERROR, "", False

    def prepare(self, step: Callable[[TeamClient], object]) -> bool:
        """step(client) before the mission; False (the outcome set) when it raised a MissionFailure."""
        try:
            step(self.client)
        except MissionFailure as failure:
            self._failed(failure)
            return False
        return True

    def fly(self, steps: Steps) -> bool:
        """The steps to their end; True on a success, else the failure is the outcome."""
        self.started = True
        try:
            steps.take(self.mission)
        except MissionFailure as failure:
            self._failed(failure)
            return False
        self.end(SUCCESS, SEATED)
        return True

    def end(self, outcome: str, reason: str) -> None:
        self.outcome, self.reason = outcome, reason

    def _failed(self, failure: MissionFailure) -> None:
        self.end(failure.kind, failure.reason)
        self.executive_lost = isinstance(failure.__cause__, ExecutiveLost)

    def publish_end(self) -> None:
        """The END state (step, leader, outcome, reason) between spins for the last messages."""
        self._spin_quietly(0.3)
        self.publisher.publish(self.mission.step, "END", self.mission.leader, self.reason, outcome=self.outcome)
        self._spin_quietly(0.2)

    def _spin_quietly(self, seconds: float) -> None:
        """Spin for the last messages; an executive already lost is no news here."""
        try:
            self.link.spin(seconds)
        except ExecutiveLost:
            pass

    def close(self) -> MissionResult:
        """The result as the run stands; then the truth monitor and the client unsubscribe."""
        result = self._result()
        self.truth.close()
        if self._own_client:
            self.client.close()
        return result

    def _result(self) -> MissionResult:
        record = self.mission.record if self.started else None
        return MissionResult(
            outcome=self.outcome, reason=self.reason, executive_lost=self.executive_lost,
            iterations=dict(record.iterations) if record else {},
            alignment_error_m=dict(record.alignment_error_m) if record else {},
            lost_sight_of_both=record.lost_sight_of_both if record else False,
            simulated_s=self.client.counts.simulated_s, seated_by_truth=self.truth.seated_placed_beams() > 0,
            commands=dict(vars(self.client.counts)), record=record, peaks=self._peaks(record))

    def _peaks(self, record: MissionRecord | None) -> dict[str, dict]:
        leaders = {s["step"]: s.get("leader") for s in record.steps} if record else {}
        return {step: {**entry, "leader": leaders.get(step)}
                for step, entry in self.client.peaks.items() if step in leaders}


def run_mission(link: ExecutiveLink, settings: dict, procedure: Procedure, steps: Steps,
                prepare: Callable[[TeamClient], object] | None = None,
                progress: Callable[[str], None] = quiet) -> MissionResult:
    """Set-up, prepare(client) if given, the steps, close: the result."""
    run = MissionRun(link, settings, procedure, progress=progress)
    try:
        if prepare is None or run.prepare(prepare):
            run.fly(steps)
    finally:
        result = run.close()
    return result
