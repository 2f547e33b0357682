"""`Team`: the two rovers of one rcc-executive, from a script or a notebook.

    from rcc_supervisor import Team
    with Team.start(seed=7) as team:          # an executive of its own, on a quiet LCM port
        team.drive(0.10)                      # m, along the rovers' +x
        views = team.observe("storage")       # each rover's stereo fit
        status = team.status("srr2k")         # numpy arrays, one row per action tick

Contract:
  - Team.start owns what it starts: the executive child process (ended on close, also when this
    process dies: processes.py) and its LCM port (a port on which nothing was heard, unless one
    is given). Team.connect joins an executive that runs already and leaves it running on close.
  - Every motion waits for its one result. A safety stop raises MissionFailure(kind
    "formation_failure"), a refused or failed command MissionFailure("error"), both with the
    executive's reason; the rovers are then stopped by the executive's own latch.
  - Without a beam between the grippers both rovers run the same profile on their own odometry;
    holding one, team drives and crabs run the follower's velocity law (§3.2.2).
  - The mission (run_mission) and its steps (step) are the ones `rcc run` takes
    (mission/sequence.py), on the same client: the records (status, wrench) go on filling.
Units: SI (m, rad, s, N, N·m); signs as in the executive: drive +x forward, crab +y left, turn
counter-clockwise positive about the beam's midpoint (alignment/actions.py).
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import lcm
import numpy as np

import rcc

from ..alignment import Crab, Drive, Procedure, Turn
from ..executive_link import ExecutiveLink
from ..executive_session import ExecutiveSession
from ..mission.runner import MissionResult, MissionRun, Steps, quiet, scenario_path
from ..mission.team_client import TeamClient
from ..settings import Settings, load_settings
from .records import Observation, Recorder, Wrench, status_dataframe

QUIET_PORT_FIRST = 7800          # where Team.start looks for a quiet LCM port (tests pass their own)
QUIET_PORT_COUNT = 100
QUIET_LISTEN_S = 0.3             # s of silence that makes a port quiet
STEPS = ("storage", "grasp", "transport", "align", "place", "verify", "depart")


def scenario_file(name: str | Path) -> Path:
    """A scenario by name (config/scenarios/NAME.toml, e.g. "single_beam") or by path."""
    path = Path(name)
    if path.suffix == ".toml":
        return path
    found = scenario_path().parent / f"{name}.toml"
    if not found.exists():
        known = sorted(p.stem for p in scenario_path().parent.glob("*.toml"))
        raise ValueError(f"unknown scenario {str(name)!r}: one of {', '.join(known)} or a .toml path")
    return found


def quiet_lcm_url(first_port: int = QUIET_PORT_FIRST, count: int = QUIET_PORT_COUNT) -> str:
    """The udpm URL of the first port from `first_port` on which no message arrives within
    QUIET_LISTEN_S (no executive or other session there)."""
    for port in range(first_port, first_port + count):
        url = f"udpm://239.255.76.67:{port}?ttl=0"
        heard = []
        lc = lcm.LCM(url)
        subscription = lc.subscribe(".*", lambda channel, _data: heard.append(channel))
        lc.handle_timeout(int(QUIET_LISTEN_S * 1000))
        lc.unsubscribe(subscription)
        del lc
        if not heard:
            return url
    raise RuntimeError(f"no quiet LCM port in {first_port}..{first_port + count - 1}")


class Team:
    """Both rovers of one executive (see the module's contract)."""

    def __init__(self, link: ExecutiveLink, settings: Settings, *, session: ExecutiveSession | None = None,
                 procedure: Procedure | str = Procedure.DESCRIBED, progress: Callable[[str], None] = quiet):
        self.link = link
        self.settings = settings
        self.session = session
        self.procedure = Procedure(procedure)
        self.progress = progress
        self.client = TeamClient.from_settings(link, settings.values)
        self.client.carrying = bool(settings.values["world"]["start_grasped"])
        self.records = Recorder(link.lc, link.inbox)
        self._run: MissionRun | None = None
        self._views: dict[str, dict] = {}

    # -- opening and closing ---------------------------------------------------------------------
    @classmethod
    def start(cls, lcm_url: str | None = None, *, scenario: str | Path | None = "single_beam",
              config: list[str | Path] = (), overrides: list[str] = (), seed: int = 7,
              start_timeout_s: float = 30.0, **options) -> Team:
        """An executive of this Team's own, in `scenario` (None: the defaults of config/*.toml,
        a team holding a beam), then each config file and each KEY=VALUE; world.seed = seed.
        A bad configuration raises SystemExit(2) with the loader's one line, before anything starts."""
        files = ([str(scenario_file(scenario))] if scenario is not None else []) + [str(p) for p in config]
        assignments = [f"world.seed={seed}", *overrides]
        settings = load_settings(files, assignments)
        session = ExecutiveSession(lcm_url or quiet_lcm_url(), files, assignments, exit_with_parent=True,
                                   start_timeout_s=start_timeout_s).open()
        return cls(session.link, settings, session=session, **options)

    @classmethod
    def connect(cls, lcm_url: str, *, config: list[str | Path] = (), overrides: list[str] = (),
                timeout_s: float = 5.0, **options) -> Team:
        """The executive already running on `lcm_url` (NoExecutive after timeout_s). `config` and
        `overrides` must be the executive's own: the mission's numbers are read from them."""
        settings = load_settings([str(p) for p in config], list(overrides))
        link = ExecutiveLink(lcm_url)
        try:
            link.self_test()
            link.wait_for_executive(timeout_s)
            link.start_heartbeat()
        except BaseException:
            link.close()
            raise
        return cls(link, settings, **options)

    def close(self) -> int | None:
        """Records and client unsubscribed; an executive this Team started is stopped (its exit
        code returned), one it joined is left running."""
        if self._run is not None:
            self._run.close()
            self._run = None
        self.records.close()
        self.client.close()
        if self.session is not None:
            return self.session.close()
        self.link.stop_heartbeat()
        self.link.close()
        return None

    def __enter__(self) -> Team:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()

    # -- motions and observations -------------------------------------------------------------
    def drive(self, distance_m: float) -> rcc.motion_result_t:
        """Both rovers along their +x (forward) by distance_m, in formation."""
        return self.client.act(Drive(float(distance_m)))

    def crab(self, distance_m: float) -> rcc.motion_result_t:
        """Both rovers along their +y (left) by distance_m, in formation."""
        return self.client.act(Crab(float(distance_m)))

    def turn(self, angle_rad: float) -> rcc.motion_result_t:
        """The team about the beam's midpoint, counter-clockwise positive."""
        return self.client.act(Turn(float(angle_rad)))

    def arm(self, reach_m: float, height_m: float, rover: str = "") -> rcc.motion_result_t:
        """Both arms (or one rover's) to reach_m forward and height_m above the carry pose."""
        return self.client.arm(f"arms to reach {reach_m:+.3f} m, height {height_m:+.3f} m", reach_m, height_m, rover)

    def observe(self, target: str = "structure") -> dict[str, Observation]:
        """Both rovers' stereo fit of `target` ("structure" or "storage"); not visible is an
        answer (Observation.valid False, with the reason), not an error."""
        _views, raw = self.client.observe(target)
        return {rover: Observation.of(message) for rover, message in raw.items()}

    # -- the mission --------------------------------------------------------------------------
    def run_mission(self, steps: str = "single_beam") -> MissionResult:
        """The whole single-beam mission ("single_beam", from the storage; start in that scenario)
        or "place_and_verify" (from a team holding a beam in front of the structure)."""
        run = MissionRun(self.link, self.settings.values, self.procedure, progress=self.progress, client=self.client)
        try:
            run.fly(Steps(steps))
        finally:
            result = run.close()
        return result

    def step(self, name: str):
        """One step of the mission, in order (STEPS): "storage" and "align" return each rover's
        RoverView at the end of the alignment; a failure raises MissionFailure."""
        if name not in STEPS:
            raise ValueError(f"unknown step {name!r}: one of {', '.join(STEPS)}")
        if self._run is None:
            self._run = MissionRun(self.link, self.settings.values, self.procedure, progress=self.progress,
                                   client=self.client)
            self.client.set_leader(self._run.mission.leader)
        mission = self._run.mission
        needs = {"grasp": "storage", "place": "align", "verify": "align"}
        if name in needs and needs[name] not in self._views:
            raise ValueError(f"step {name!r} needs step {needs[name]!r} first")
        action = {"storage": mission.storage, "grasp": lambda: mission.grasp(self._views["storage"]),
                  "transport": mission.transport, "align": mission.align_structure,
                  "place": lambda: mission.place(self._views["align"]),
                  "verify": lambda: mission.verify(self._views["align"]), "depart": mission.depart}[name]
        views = action()
        if views is not None:
            self._views[name] = views
        return views

    # -- what was recorded --------------------------------------------------------------------
    def status(self, rover: str) -> dict[str, np.ndarray]:
        """The rover's per-tick status since the Team opened (records.Recorder.status)."""
        return self.records.status(rover)

    def status_frame(self, rover: str):
        """status(rover) as a pandas DataFrame (the [pandas] extra; without it a
        ModuleNotFoundError that names it)."""
        return status_dataframe(self.status(rover))

    def wrench(self, rover: str) -> Wrench:
        """The rover's wrist samples since the Team opened, at the F/T rate."""
        return self.records.wrench(rover)

    @property
    def lcm_url(self) -> str:
        return self.link.lcm_url

    @property
    def time_s(self) -> float:
        """The executive's simulated time at its last message (s)."""
        return self.link.last_executive_utime * 1e-6


__all__ = ["Team", "STEPS", "quiet_lcm_url", "scenario_file"]
