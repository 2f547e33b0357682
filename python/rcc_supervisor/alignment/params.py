"""The alignment's parameters, from the [alignment] section of the one RCC configuration
(config/supervisor.toml; declared in cpp/core/include/rcc/core/supervisor_config.h)."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class AlignmentParams:
    tolerance_m: float = 0.01
    search_step_m: float = 0.05
    search_budget_steps: int = 10
    max_iterations: int = 12
    min_turn_rad: float = math.radians(1.0)
    min_motion_m: float = 0.002
    max_open_loop_drive_m: float = 0.1
    max_spacing_error_m: float = 0.03
    max_heading_difference_rad: float = math.radians(2.5)
    previous_fixed_turn_rad: float = math.radians(5.0)

    @staticmethod
    def from_config(config: dict) -> AlignmentParams:
        """From the nested dict of the effective configuration (rcc_supervisor.settings)."""
        a = config["alignment"]
        return AlignmentParams(
            tolerance_m=a["tolerance_m"], search_step_m=a["search_step_m"],
            search_budget_steps=a["search_budget_steps"], max_iterations=a["max_iterations"],
            min_turn_rad=a["min_turn_rad"], min_motion_m=a["min_motion_m"],
            max_open_loop_drive_m=a["max_open_loop_drive_m"], max_spacing_error_m=a["max_spacing_error_m"],
            max_heading_difference_rad=a["max_heading_difference_rad"],
            previous_fixed_turn_rad=a["previous_fixed_turn_rad"])
