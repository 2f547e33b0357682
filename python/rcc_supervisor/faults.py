"""Run-time fault injection from the supervisor (simulation only; docs/faults.md).

A fault is scheduled on the executive by an authenticated KIND_INJECT_FAULT command, signed like
every other. Its spec, as `rcc run --fault` takes it:

    NAME:rover=srr,start_s=2.0,duration_s=0.1,force_y_n=100

NAME is one of FAULTS; `rover` only for per-rover faults; start_s is simulated time of the world's
clock (at or after its time now); duration_s > 0 (executive_abort: none); the magnitude under its
config key, whose name carries its unit (the same keys as [faults.NAME] in config/faults.toml).
The executive checks everything again and rejects a bad fault with a named reason.
"""

from __future__ import annotations

import math

import rcc

# name -> (per rover, magnitude key or None): mirrors cpp/core/src/fault_schedule.cc.
FAULTS: dict[str, tuple[bool, str | None]] = {
    "ft_stuck": (True, None),
    "ft_spike_force_y": (True, "force_y_n"),
    "ft_spike_torque_z": (True, "torque_z_nm"),
    "ft_nan": (True, None),
    "ft_drift_force_y": (True, "force_y_rate_n_per_s"),
    "ft_drift_torque_z": (True, "torque_z_rate_nm_per_s"),
    "ft_dropout": (True, None),
    "link_outage": (False, None),
    "link_loss": (False, "loss_probability"),
    "wheel_slip": (True, "traction_scale"),
    "vision_glare": (True, "radius_px"),
    "camera_yaw": (True, "yaw_error_rad"),
    "camera_baseline": (True, "baseline_error"),
    "executive_abort": (False, None),
}


class FaultSpecError(ValueError):
    """A --fault spec that cannot be a fault; the message names what is wrong."""


def parse_fault_spec(spec: str) -> dict:
    """'NAME:key=value,...' -> the KIND_INJECT_FAULT fields of command_t."""
    name, _, rest = spec.partition(":")
    name = name.strip()
    if name not in FAULTS:
        raise FaultSpecError(f"--fault {spec!r}: {name!r} is not a fault; accepted: {', '.join(FAULTS)}")
    per_rover, magnitude_key = FAULTS[name]
    allowed = {"start_s", "duration_s"} | ({"rover"} if per_rover else set()) | (
        {magnitude_key} if magnitude_key else set())
    values: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, eq, value = item.partition("=")
        if not eq or key not in allowed:
            raise FaultSpecError(f"--fault {spec!r}: {item!r} is not key=value with a key of "
                                 f"{sorted(allowed)}")
        values[key] = value.strip()
    fields = {"fault": name, "rover": values.get("rover", "srr" if per_rover else "")}
    for key, field in (("start_s", "fault_start_s"), ("duration_s", "fault_duration_s"),
                       (magnitude_key, "fault_magnitude")):
        if key is None or key not in values:
            continue
        try:
            number = float(values[key])
        except ValueError:
            raise FaultSpecError(f"--fault {spec!r}: {key} = {values[key]!r} is not a number") from None
        if not math.isfinite(number):
            raise FaultSpecError(f"--fault {spec!r}: {key} = {values[key]!r} is not finite")
        fields[field] = number
    if name != "executive_abort" and "fault_duration_s" not in fields:
        raise FaultSpecError(f"--fault {spec!r}: duration_s is required (> 0 s)")
    return fields


def inject_fault(link, fields: dict, timeout_s: float = 10.0) -> rcc.motion_result_t:
    """Sends KIND_INJECT_FAULT with `fields` (parse_fault_spec) and waits for its result; raises
    FaultSpecError with the executive's reason when it is refused."""
    exchange = link.request(rcc.command_t.KIND_INJECT_FAULT, timeout_s=timeout_s, **fields)
    if exchange.ack is None:
        raise FaultSpecError(f"fault {fields['fault']}: no acknowledgement from the executive")
    if not exchange.ack.accepted:
        raise FaultSpecError(f"fault {fields['fault']} refused: {exchange.ack.reason}")
    result = link.wait_result(exchange, timeout_s)
    if result.reason_code != rcc.motion_result_t.REASON_NONE:
        raise FaultSpecError(f"fault {fields['fault']} not scheduled: {result.reason}")
    return result
