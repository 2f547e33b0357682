"""The alignment state machine of §3.2.1 (Fig. 2, Fig. 3): pure decision logic.

Observations in, the next actions out; no LCM, no I/O, no clock, so every rule is unit-testable
from hand-made observations (tests/python/test_alignment_rules.py). The mission
(rcc_supervisor.mission) feeds it the executive's observations and executes what it decides.
"""

from .actions import Action, Crab, Drive, IndependentCrab, IndependentDrive, IndependentTurn, Turn, describe_actions
from .geometry import ROVERS, AlignmentTarget, RoverGeometry, TeamGeometry, correction, eq2_turn_rad, eq3_turn_rad
from .machine import AlignmentMachine, Decision, Procedure, State
from .params import AlignmentParams
from .view import RoverView

__all__ = [
    "Action", "AlignmentMachine", "AlignmentParams", "AlignmentTarget", "Crab", "Decision", "Drive",
    "IndependentCrab", "IndependentDrive", "IndependentTurn", "Procedure", "ROVERS", "RoverGeometry", "RoverView", "State", "TeamGeometry",
    "Turn", "correction", "describe_actions", "eq2_turn_rad", "eq3_turn_rad",
]
