// Formation steering: the follower's corrections across its motion, on top of the paper's speed
// law (§3.2.2 "steering adjustments to account for off-axis formation errors"; §5 "use of
// force-torque feedback to maintain formations during turns").
//
// Formation errors, each seen through a wrist (rover frame x forward, y left, z up; the wrench
// the beam exerts on the gripper, as in correction_sign.h):
//   spacing   E_S = F_Y − F_Y0            the beam's load along itself: the rovers' spacing
//                                         (k_y = world.wrist.lateral_stiffness_n_per_m per wrist)
//   along     E_A = (E_D,F + E_D,L)/2     one rover ahead of the other yaws the beam against both
//                                         wrists alike (E_D = T_Z − T_Z0 − l·F_Y, Eq. 5, of each)
//   heading   E_H = E_D,L − E_D,F         the two chassis' heading difference twists the wrists
//                                         against each other; E_D,L comes over the link
// E_D,F alone carries both; the mean and the difference split them, so the along and heading
// channels never act on the same error.
//
// The law, once per action tick, with s >= 0 the follower's commanded speed (m/s, before the
// corrections; a turn's w·r), σ = +1 for a follower on the left of the leader, −1 on the right:
//   drive:  crab angle   α = C_S(E_S)          δv_y = s·tan α
//   crab:   drive angle  β = σ·C_A(E_A)        δv_x = s·tan β      (C_A = along_crab)
//   turn:   α as in a drive, and β = σ·C_T(E_A) along the arc      (C_T = along_turn)
//   all:    curvature    κ = −C_H(E_H)         δω  = s·κ
// where each channel C(E) = clamp(K_P·E + K_I·ΣE, ±max), slewed to change by at most max_step
// per tick, ΣE a plain sum of per-tick errors clamped to ±integral_max and not grown while the
// output is saturated in the error's direction (anti-windup). The paper's speed law (Eq. 4-7)
// keeps the along-track error of drives and the spacing of crabs, as in the paper; under this
// law a drive's speed law reads E_A of both wrists in place of E_D,F (which also carries half
// of E_H, a twist no speed removes), and the leader slows while its own wrist is loaded
// (leader_pace.h). In a crab each rover, leader and follower, also holds its own gyro heading
// (crab_heading_hold.h): a heading change both chassis share twists both wrists like E_A.
//
// Signs. Moving along F_Y relieves it, whatever the side (the crab law's rule): α = +K·E_S.
// A follower ahead in a crab or along a turn's arc twists both wrists like a drive's (T_Z > 0
// with the follower on the right, < 0 on the left, correction_sign.h): it steers back by
// β = σ·K·E_A. A follower
// yawed counter-clockwise of the leader twists its own wrist clockwise (E_D,F < 0) and the
// leader's counter-clockwise (E_D,L > 0): E_H > 0 asks for a clockwise yaw rate, κ = −K·E_H.
//
// Stability (the linearised loops, one at a time, gains at their defaults). Spacing: δẏ = s·α
// with E_S = −k·δy (k ≈ k_y/2, the two wrists in series) gives δẏ = −s·K_P·k·δy, a first-order
// loop with time constant 1/(s·K_P·k) = 1.8 s at V_B 2.4 cm/s; the 10 Hz tick keeps it stable
// while T·s·K_P·k < 2, s < 0.85 m/s, far above any V_B the commands accept (0.5 m/s). Heading:
// δψ̇ = s·κ with E_H = 2·k_ψ·δψ (k_ψ = world.wrist.yaw_stiffness_nm_per_rad) gives a time
// constant 1/(2·s·K_P·k_ψ) = 1.2 s. The slew limits (max_step) keep the wheels' steer targets
// slowly varying: the plant's wheels do not roll until they are within 3° of their target
// (core/plant.h), so a correction that jumps stalls the wheel it meant to steer.
//
// Non-finite inputs: a channel whose error is not finite holds its output and its ΣE and the
// step reports it (held); an unknown E_D,L (NaN: the link has not delivered one) holds the
// heading and along channels, the spacing channel goes on. The safety monitor stops the rover on the samples that made a NaN.
//
// RT safe after construction: no allocation, no exceptions.
#pragma once

#include <string_view>

#include "rcc/core/correction_sign.h"
#include "rcc/core/steering_config.h"

namespace rcc::core {

/// Which law keeps the formation: the paper's speed law alone, or with this steering.
enum class FormationLaw : int { kPaper = 1, kSteering = 2 };

/// "paper" or "steering" (config control.formation); throws ConfigError for any other name.
FormationLaw formation_law_named(std::string_view name);
std::string_view formation_law_name(FormationLaw law) noexcept;

/// E_A = (E_D,F + E_D,L)/2: one rover ahead yaws the beam against both wrists alike (N·m).
inline double along_error_nm(double follower_drive_error_nm, double leader_drive_error_nm) noexcept {
  return 0.5 * (follower_drive_error_nm + leader_drive_error_nm);
}

/// The formation motions the steering corrects.
enum class SteeredMotion { kDrive, kCrab, kTurn };

/// One PI channel with output clamp, slew and conditional integration (see the header comment).
class SteeringChannel {
 public:
  SteeringChannel() = default;
  explicit SteeringChannel(const SteeringChannelConfig& config) noexcept : config_(config) {}
  void reset() noexcept { integral_ = 0.0, output_ = 0.0; }
  /// One tick with error `e`; returns the output. A non-finite `e` holds output and ΣE.
  double step(double e) noexcept;
  double output() const noexcept { return output_; }
  double integral() const noexcept { return integral_; }

 private:
  SteeringChannelConfig config_;
  double integral_ = 0.0;
  double output_ = 0.0;
};

struct SteeringInput {
  SteeredMotion motion = SteeredMotion::kDrive;
  FollowerSide side = FollowerSide::kRight;
  double speed_mps = 0.0;              // s: the follower's commanded speed before steering, >= 0
  double spacing_error_n = 0.0;        // E_S = F_Y − F_Y0
  double drive_error_nm = 0.0;         // E_D,F (Eq. 5)
  double leader_drive_error_nm = 0.0;  // E_D,L; NaN when the link has not delivered it
};

struct SteeringStep {
  double dvx_mps = 0.0;       // add to the body command
  double dvy_mps = 0.0;
  double dyaw_radps = 0.0;
  double crab_angle_rad = 0.0;   // α
  double drive_angle_rad = 0.0;  // β (signed by the side)
  double curvature_per_m = 0.0;  // κ
  bool held = false;             // some channel held on a non-finite error
};

class FormationSteering {
 public:
  /// Validates `config` ([control.steering]); throws ConfigError naming the key. Not RT safe.
  explicit FormationSteering(const SteeringConfig& config);
  /// Starts a motion: every channel's output and ΣE to zero. RT safe.
  void begin() noexcept;
  /// One action tick. RT safe.
  SteeringStep step(const SteeringInput& in) noexcept;

 private:
  SteeringChannel spacing_;
  SteeringChannel along_crab_;
  SteeringChannel along_turn_;
  SteeringChannel heading_;
};

}  // namespace rcc::core
