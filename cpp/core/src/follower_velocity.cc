// The follower's velocity controller (see follower_velocity.h).
#include "rcc/core/follower_velocity.h"

#include <cmath>

namespace rcc::core {
namespace {

const ControlConfig& validated(const ControlConfig& config) {
  validate_fields(config, "control");
  return config;
}

}  // namespace

FollowerVelocityController::FollowerVelocityController(const ControlConfig& config)
    : drive_(validated(config).drive, "control.drive"),
      crab_(config.crab, "control.crab"),
      lever_arm_m_(config.lateral_force_lever_arm_m) {}

bool FollowerVelocityController::capture_reference(const Wrench& mean) noexcept {
  if (!mean.all_finite()) return false;
  return set_reference(reference_from(mean, lever_arm_m_));
}

bool FollowerVelocityController::set_reference(const FormationReference& reference) noexcept {
  if (!std::isfinite(reference.torque_z0_nm) || !std::isfinite(reference.force_y0_n)) return false;
  reference_ = reference;
  has_reference_ = true;
  return true;
}

bool FollowerVelocityController::begin_motion(MotionAxis axis, Direction direction,
                                              FollowerSide side, double base_speed_mps,
                                              double last_velocity_mps) noexcept {
  PiVelocityLaw& law = axis == MotionAxis::kDrive ? drive_ : crab_;
  if (!law.begin(correction_sign(axis, direction, side), base_speed_mps, last_velocity_mps)) {
    return false;
  }
  PiVelocityLaw& other = axis == MotionAxis::kDrive ? crab_ : drive_;
  other.end();
  axis_ = axis;
  return true;
}

void FollowerVelocityController::end_motion() noexcept {
  drive_.end();
  crab_.end();
}

double FollowerVelocityController::error(const Wrench& mean) const noexcept {
  return axis_ == MotionAxis::kDrive ? drive_error_nm(mean, reference_, lever_arm_m_)
                                     : crab_error_n(mean, reference_);
}

PiStep FollowerVelocityController::step(const Wrench& mean) noexcept {
  // A non-finite component anywhere means a broken sample: hold, even if E itself came out finite.
  const double e = mean.all_finite() ? error(mean) : std::nan("");
  return active().step(e);
}

PiStep FollowerVelocityController::step_on_drive_error(const Wrench& mean, double drive_error_nm) noexcept {
  const bool usable = axis_ == MotionAxis::kDrive && mean.all_finite() && std::isfinite(drive_error_nm);
  return active().step(usable ? drive_error_nm : std::nan(""));
}

}  // namespace rcc::core
