"""RCC_SUPERVISOR_STATE: every decision of the supervisor, so that a log alone explains each move."""

from __future__ import annotations

import math

import rcc

from .. import _channels as channels
from ..alignment import Decision, describe_actions
from ..alignment.geometry import chassis_yaw_rad

ROVER_INDEX = {"srr": 0, "srr2k": 1}


class StatePublisher:
    def __init__(self, link):
        self.link = link
        self.published = 0

    def publish(self, step: str, fsm_state: str, leader: str, message: str, *, target: str = "",
                decision: Decision | None = None, outcome: str = "") -> rcc.supervisor_state_t:
        s = rcc.supervisor_state_t()
        s.utime = self.link.last_executive_utime
        s.session_id = self.link.session_id
        s.mission_step = step
        s.fsm_state = fsm_state
        s.leader = leader
        s.target = target
        s.message = message
        s.outcome = outcome
        nan2 = [math.nan, math.nan]
        s.range_x_m, s.lateral_y_m, s.heading_rad = list(nan2), list(nan2), list(nan2)
        s.correction_x_m, s.correction_y_m = list(nan2), list(nan2)
        s.last_action = ""
        if decision is not None:
            s.alignment_phase = decision.phase
            s.iteration = decision.iteration
            s.search_steps = decision.search_steps
            s.last_action = describe_actions(decision.actions)
            for rover, view in decision.views.items():
                i = ROVER_INDEX[rover]
                if view.sees:
                    s.range_x_m[i] = view.range_x_m
                    s.lateral_y_m[i] = view.lateral_y_m
                    s.heading_rad[i] = chassis_yaw_rad(view)
            for rover, (d_x, d_y) in decision.corrections.items():
                s.correction_x_m[ROVER_INDEX[rover]] = d_x
                s.correction_y_m[ROVER_INDEX[rover]] = d_y
            s.srr_sees = decision.views["srr"].sees
            s.srr2k_sees = decision.views["srr2k"].sees
        self.link.lc.publish(channels.RCC_SUPERVISOR_STATE, s.encode())
        self.published += 1
        return s
