"""How a mission or a trial ends (§4.2): success, or a failure recorded by kind.

  formation_failure  a rover's wrench monitor stopped the team (sustained |T_Z| or |F_Y| beyond
                     the thresholds of §3.2.2)
  alignment_failure  no convergence, or sight lost beyond the search budget (or, with the
                     previous procedure, lost at all), or a grip that finds no beam end after the
                     storage alignment believed itself good
  placement_failure  the alignment was believed good but the vision check after release does not
                     confirm a seated beam
  error              the harness: an executive that did not answer, refused a command, crashed
"""

from __future__ import annotations

SUCCESS = "success"
FORMATION = "formation_failure"
ALIGNMENT = "alignment_failure"
PLACEMENT = "placement_failure"
ERROR = "error"
OUTCOMES = (SUCCESS, FORMATION, ALIGNMENT, PLACEMENT, ERROR)


class MissionFailure(RuntimeError):
    """Ends the mission: the rovers are stopped and the failure is reported by kind."""

    def __init__(self, kind: str, reason: str):
        if kind not in OUTCOMES or kind == SUCCESS:
            raise ValueError(f"kind = {kind!r}: accepted one of {OUTCOMES[1:]}")
        super().__init__(f"{kind}: {reason}")
        self.kind = kind
        self.reason = reason
