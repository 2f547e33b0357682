// Eq. 4 and Eq. 7 of §3.2.2 (see pi_velocity.h).
#include "rcc/core/pi_velocity.h"

#include <algorithm>
#include <cmath>

namespace rcc::core {

PiGainsSi to_si(const PiGainsConfig& gains) noexcept {
  PiGainsSi si;
  // (cm/s) per unit -> (m/s) per SI unit of the error; ΣE_MAX unit -> SI.
  const double per_si = 1.0 / gains.error_unit.si_per_unit;
  si.kp_mps_per_unit = gains.kp_cmps_per_unit * kMetresPerCentimetre * per_si;
  si.ki_mps_per_unit = gains.ki_cmps_per_unit * kMetresPerCentimetre * per_si;
  si.integral_max = gains.integral_max * gains.error_unit.si_per_unit;
  si.max_step_mps = gains.max_step_cmps * kMetresPerCentimetre;
  si.base_speed_mps = gains.base_speed_cmps * kMetresPerCentimetre;
  return si;
}

namespace {

const PiGainsConfig& validated(const PiGainsConfig& gains, std::string_view section) {
  validate_fields(gains, section);
  return gains;
}

}  // namespace

PiVelocityLaw::PiVelocityLaw(const PiGainsConfig& gains, std::string_view section)
    : gains_(to_si(validated(gains, section))) {}

bool PiVelocityLaw::begin(int sign, double base_speed_mps, double last_velocity_mps) noexcept {
  if ((sign != 1 && sign != -1) || !std::isfinite(base_speed_mps) || base_speed_mps < 0.0 ||
      !std::isfinite(last_velocity_mps)) {
    return false;
  }
  in_motion_ = true;
  sign_ = sign;
  base_speed_mps_ = base_speed_mps;
  last_velocity_mps_ = last_velocity_mps;
  integral_ = 0.0;
  return true;
}

void PiVelocityLaw::end() noexcept {
  in_motion_ = false;
  last_velocity_mps_ = 0.0;
}

PiStep PiVelocityLaw::step(double error) noexcept {
  PiStep out;
  out.error = error;
  out.integral = integral_;
  out.unlimited_mps = last_velocity_mps_;
  out.velocity_mps = last_velocity_mps_;
  if (!in_motion_) {
    out.status = PiStatus::kNotInMotion;
    return out;
  }
  if (!std::isfinite(error)) {
    out.status = PiStatus::kHeldNonFinite;
    return out;
  }
  integral_ = std::clamp(integral_ + error, -gains_.integral_max, gains_.integral_max);
  const double v_new =
      base_speed_mps_ + sign_ * (gains_.kp_mps_per_unit * error + gains_.ki_mps_per_unit * integral_);
  double v = v_new;
  if (v_new - last_velocity_mps_ > gains_.max_step_mps) {
    v = last_velocity_mps_ + gains_.max_step_mps;
  } else if (v_new - last_velocity_mps_ < -gains_.max_step_mps) {
    v = last_velocity_mps_ - gains_.max_step_mps;
  }
  out.status = PiStatus::kUpdated;
  out.integral = integral_;
  out.unlimited_mps = v_new;
  out.velocity_mps = v;
  out.rate_limited = v != v_new;
  last_velocity_mps_ = v;
  return out;
}

}  // namespace rcc::core
