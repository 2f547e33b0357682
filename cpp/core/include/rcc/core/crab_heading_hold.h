// The crab's heading hold under the steering law: each rover of a steered team crab, leader and
// follower alike, holds the chassis heading it had when the crab began, from its own yaw-rate
// gyro (core/plant.h, WheelOdometry::gyro_yaw_rad).
//
//   δψ = ψ_gyro − ψ_gyro,start                 (rad, + counter-clockwise about up)
//   κ  = −C_G(δψ)                              (1/m)
//   δω = s·κ                                   (rad/s, added to the crab's body yaw rate)
//
// with C_G = crab_heading, a steering channel (formation_steering.h: PI, clamp, slew, anti-windup)
// and s >= 0 the rover's commanded crab speed (m/s). Scaled by the speed as every steering
// correction is: a yaw rate at rest would turn the wheels from the crab's angle towards a point
// turn's, and the plant's wheels do not roll until they are back within 3° of their target
// (core/plant.h), which stalls the crab (at Table III seed 3, trial 26, an unscaled hold left the
// follower's wheels steering while the speed law asked 7 cm/s and its F_Y reached the stop).
//
// Why both rovers, and from the gyro: a crab's wheels slip sideways in the sand, and the slip
// yaws a chassis (at world seed 27183, Table III trial 854, both chassis turned counter-clockwise
// at 0.1-0.2°/s through a 0.33 m crab, the leader faster). Two chassis yawing alike against a
// beam they both hold twist both wrists alike, which the wrists cannot tell from one rover ahead
// of the other (the along error E_A, formation_steering.h): the follower's along channel drove
// at an error it could not close, and the leader's wrist reached the 4 N·m stop. A heading
// reference of its own (the gyro: its bias is 8°/h, 0.04° over a 20 s crab) lets each chassis
// keep its heading, so what is left on the wrists is the formation's own error.
//
// Stability: δψ̇ = δω = −s·K_P·δψ (the wheels realise a commanded yaw rate within a tick) is a
// first-order loop with time constant 1/(s·K_P) (2.2 s at V_B 1.5 cm/s and the default K_P);
// the 10 Hz tick keeps it stable while T·s·K_P < 2, s < 0.67 m/s, above any speed the commands
// accept (0.5 m/s). The integral removes a steady slip of r_s rad per metre: at equilibrium
// K_I·ΣE = r_s, within the clamp (integral_max·K_I ≥ the slips seen, 0.23 rad/m in trial 854). The wrist's yaw
// stiffness only resists the chassis' motion relative to the beam; it adds damping, not gain.
//
// A non-finite gyro heading holds the channel (the output keeps its last value).
// Pure and RT safe after construction: no allocation, no exceptions.
#pragma once

#include <algorithm>
#include <cmath>

#include "rcc/core/formation_steering.h"
#include "rcc/core/steering_config.h"

namespace rcc::core {

class CrabHeadingHold {
 public:
  /// Validates nothing: `config` is validated with [control.steering] (FormationSteering).
  explicit CrabHeadingHold(const SteeringChannelConfig& config) noexcept : channel_(config) {}
  /// Starts a crab at gyro heading `gyro_yaw_rad`. RT safe.
  void begin(double gyro_yaw_rad) noexcept {
    start_yaw_rad_ = gyro_yaw_rad;
    channel_.reset();
  }
  /// One action tick at gyro heading `gyro_yaw_rad` and commanded crab speed `speed_mps` (>= 0;
  /// non-finite or negative: 0): the yaw rate to add, rad/s. RT safe.
  double yaw_rate_radps(double gyro_yaw_rad, double speed_mps) noexcept {
    const double s = std::isfinite(speed_mps) ? std::max(speed_mps, 0.0) : 0.0;
    return -s * channel_.step(gyro_yaw_rad - start_yaw_rad_);
  }
  double start_yaw_rad() const noexcept { return start_yaw_rad_; }

 private:
  SteeringChannel channel_;
  double start_yaw_rad_ = 0.0;
};

}  // namespace rcc::core
