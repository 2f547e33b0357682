"""The vision check after release (mission step verify): is the new course seated where planned?

From each rover's view of the top course before release (phase 2's last, the course below) and
after (the new course), measured level in Eq. 1's frame (`level_along_up_m`: the rover frame
turned about its x axis by the roll the fitted beam axis gives):
    rise   = up(after) - up(before)          seated: |rise - beam height| <= seat tolerance
    along  = along(after) - along(before)    at the planned course offset within the capture
    across = X(after) - X(before)            tolerance, and no range shift beyond it
In the rover frame a rover rolled by φ would read the 0.1 m course offset as 0.1·sin φ of rise
(3.5 mm at 2°, past the 6 mm seat tolerance with the furrows' roll; docs/alignment.md). Pitch
stays in: the fit of one beam's front face does not show it.
"""

from __future__ import annotations

from ..alignment import RoverView
from ..alignment.geometry import level_along_up_m


def seat_check(before: dict[str, RoverView], after: dict[str, RoverView], beam_height_m: float,
               course_offset_m: float, seat_height_tolerance_m: float,
               capture_tolerance_m: float) -> tuple[dict[str, dict[str, float]], list[str]]:
    """(per rover: rise_m, lateral_shift_m, range_shift_m; the problems, empty when seated)."""
    checks, problems = {}, []
    for r, view in after.items():
        if not view.sees:
            problems.append(f"{r} cannot see the structure after release ({view.reason})")
            continue
        (along, up), (along_before, up_before) = level_along_up_m(view), level_along_up_m(before[r])
        dz, dy = up - up_before, along - along_before
        dx = view.range_x_m - before[r].range_x_m
        checks[r] = {"rise_m": dz, "lateral_shift_m": dy, "range_shift_m": dx}
        if abs(dz - beam_height_m) > seat_height_tolerance_m:
            problems.append(f"{r}: the top course rose {dz * 100:.1f} cm, not one beam height "
                            f"({beam_height_m * 100:.0f} cm): not seated")
        if abs(dy - course_offset_m) > capture_tolerance_m or abs(dx) > capture_tolerance_m:
            problems.append(f"{r}: the new course sits {dy * 100:+.1f} cm along and {dx * 100:+.1f} cm "
                            f"across the course below, not at the planned {course_offset_m * 100:+.0f} cm")
    return checks, problems
