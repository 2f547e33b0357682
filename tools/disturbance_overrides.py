"""The world's disturbances by source, as the config overrides that switch each one off
(docs/world.md, "Disturbances"). Shared by the tools that measure what a source does alone or
what the world does without any (solver_convergence.py, heading_wander.py)."""

from __future__ import annotations

OFF = {
    "soil patches": ["world.soil.slip_log_sigma=0", "world.soil.rolling_resistance_log_sigma=0",
                     "world.soil.sinkage_log_sigma=0"],
    "drive ripple": ["world.wheel_drive.ripple_once_per_rev=0", "world.wheel_drive.ripple_gear_mesh=0"],
    "kinematic errors": ["world.srr.wheel_radius_bias=0", "world.srr2k.wheel_radius_bias=0",
                         "world.kinematic_error.wheel_radius_sigma=0",
                         "world.kinematic_error.steering_offset_sigma_rad=0",
                         "world.kinematic_error.wheel_radius_per_wheel_sigma=0",
                         "world.kinematic_error.steering_offset_per_wheel_sigma_rad=0"],
    "roughness": ["world.terrain.roughness_rms_m=0"],
    "furrows": ["world.furrows.rms_m=0"],
}

# Flat, error-free sand: every source off.
ERROR_FREE = [override for source in OFF.values() for override in source]


def only(source: str) -> list[str]:
    """Every source off but `source`."""
    if source not in OFF:
        raise KeyError(f"unknown disturbance {source!r}; known: {', '.join(OFF)}")
    return [override for name, overrides in OFF.items() if name != source for override in overrides]
