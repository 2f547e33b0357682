"""The scripting API: `Team` (an executive's two rovers: drive, crab, turn, observe, the mission and
its steps, status and wrench as numpy) and what it hands back. docs/api.md is its guide."""

from ..mission.outcome import MissionFailure
from ..mission.runner import MissionResult
from .records import Observation, Wrench
from .team import STEPS, Team, quiet_lcm_url, scenario_file

__all__ = ["Team", "STEPS", "Observation", "Wrench", "MissionResult", "MissionFailure", "quiet_lcm_url",
           "scenario_file"]
