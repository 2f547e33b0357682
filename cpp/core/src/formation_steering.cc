// Formation steering (see formation_steering.h).
#include "rcc/core/formation_steering.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcc/core/params.h"

namespace rcc::core {
namespace {

double clamp_abs(double x, double limit) { return std::clamp(x, -limit, limit); }

const SteeringConfig& validated(const SteeringConfig& config) {
  validate_fields(config, "control.steering");
  return config;
}

double side_sign(FollowerSide side) { return side == FollowerSide::kLeft ? 1.0 : -1.0; }

}  // namespace

FormationLaw formation_law_named(std::string_view name) {
  if (name == "paper") return FormationLaw::kPaper;
  if (name == "steering") return FormationLaw::kSteering;
  throw ConfigError("control.formation = \"" + std::string(name) +
                    "\" is not a formation law; accepted: \"paper\", \"steering\"");
}

std::string_view formation_law_name(FormationLaw law) noexcept {
  return law == FormationLaw::kPaper ? "paper" : "steering";
}

double SteeringChannel::step(double e) noexcept {
  if (!std::isfinite(e)) return output_;
  const double unsaturated = config_.kp * e + config_.ki * integral_;
  const bool saturated_along = std::abs(unsaturated) >= config_.max && unsaturated * e > 0.0;
  if (!saturated_along) integral_ = clamp_abs(integral_ + e, config_.integral_max);
  const double target = clamp_abs(config_.kp * e + config_.ki * integral_, config_.max);
  output_ += clamp_abs(target - output_, config_.max_step);
  return output_;
}

FormationSteering::FormationSteering(const SteeringConfig& config)
    : spacing_(validated(config).spacing),
      along_crab_(config.along_crab),
      along_turn_(config.along_turn),
      heading_(config.heading) {}

void FormationSteering::begin() noexcept {
  spacing_.reset();
  along_crab_.reset();
  along_turn_.reset();
  heading_.reset();
}

SteeringStep FormationSteering::step(const SteeringInput& in) noexcept {
  SteeringStep out;
  const double s = std::isfinite(in.speed_mps) ? std::max(in.speed_mps, 0.0) : 0.0;
  const double sigma = side_sign(in.side);
  out.held = !std::isfinite(in.spacing_error_n) || !std::isfinite(in.drive_error_nm) ||
             !std::isfinite(in.leader_drive_error_nm);
  if (in.motion != SteeredMotion::kCrab) out.crab_angle_rad = spacing_.step(in.spacing_error_n);
  const double along = along_error_nm(in.drive_error_nm, in.leader_drive_error_nm);
  if (in.motion == SteeredMotion::kCrab) out.drive_angle_rad = sigma * along_crab_.step(along);
  if (in.motion == SteeredMotion::kTurn) out.drive_angle_rad = sigma * along_turn_.step(along);
  out.curvature_per_m = -heading_.step(in.leader_drive_error_nm - in.drive_error_nm);
  out.dvy_mps = s * std::tan(out.crab_angle_rad);
  out.dvx_mps = s * std::tan(out.drive_angle_rad);
  out.dyaw_radps = s * out.curvature_per_m;
  return out;
}

}  // namespace rcc::core
