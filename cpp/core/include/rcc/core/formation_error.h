// The formation errors the follower regulates to zero (§3.2.2, Eq. 5 and 6), and their references.
//
//   E_D = T_Z − T_Z0 − T_FY      Eq. 5, drive: torque about the vertical axis
//   E_C = F_Y − F_Y0             Eq. 6, crab: lateral force
//
// The wrench is the one the beam exerts on the follower's gripper (rover frame x forward, y left,
// z up; see correction_sign.h for what the signs mean). Errors are in N·m (drive) and N (crab).
//
// T_FY, "the torque about the vertical axis due to lateral forces rather than angular
// misalignment of the beam", is T_FY = l · F_Y: a lateral force F_Y acting at the grasp point
// r = (l, 0, 0) makes τ_z = r_x·F_y − r_y·F_x = l·F_Y about the sensor origin. l is
// `control.lateral_force_lever_arm_m`: the x distance (rover frame, + forward) from the F/T
// sensor origin to the grasp point.
//
// References. T_Z0 is the reference of the misalignment torque T_Z − T_FY and F_Y0 that of the
// lateral force, both captured from one averaged wrench taken in formation before the first
// motion (§4.1: "the reference torques and forces are set to the initial values"). Capturing
// takes T_Z0 = T_Z − l·F_Y of that wrench, so both errors are exactly zero in the captured state
// and the follower settles back to the captured formation; taking T_Z0 = T_Z would leave a bias
// E_D = −l·F_Y0 and make the follower settle off it. References are kept across motions and
// repetitions (the paper does not reset them) until captured again.
//
// RT safe (inline arithmetic, no allocation, no exceptions).
#pragma once

#include "rcc/core/wrench.h"

namespace rcc::core {

struct FormationReference {
  double torque_z0_nm = 0.0;  // T_Z0: reference misalignment torque about z (N·m)
  double force_y0_n = 0.0;    // F_Y0: reference lateral force (N)
};

/// T_FY = l · F_Y (N·m): the part of T_Z that a lateral force at the grasp point makes.
constexpr double lateral_force_torque_nm(double force_y_n, double lever_arm_m) noexcept {
  return lever_arm_m * force_y_n;
}

/// Eq. 5: E_D = T_Z − T_Z0 − T_FY (N·m).
inline double drive_error_nm(const Wrench& wrench, const FormationReference& reference,
                             double lever_arm_m) noexcept {
  return wrench.torque_nm.z() - reference.torque_z0_nm -
         lateral_force_torque_nm(wrench.force_n.y(), lever_arm_m);
}

/// Eq. 6: E_C = F_Y − F_Y0 (N).
inline double crab_error_n(const Wrench& wrench, const FormationReference& reference) noexcept {
  return wrench.force_n.y() - reference.force_y0_n;
}

/// The references that make both errors zero for `initial` (an averaged wrench in formation).
/// Non-finite in, non-finite out: callers check (FollowerVelocityController::capture_reference).
inline FormationReference reference_from(const Wrench& initial, double lever_arm_m) noexcept {
  return {initial.torque_nm.z() - lateral_force_torque_nm(initial.force_n.y(), lever_arm_m),
          initial.force_n.y()};
}

}  // namespace rcc::core
