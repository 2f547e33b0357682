// The simulated world in ODE behind core::Plant: the sand pit (seeded heightfield), the two
// heterogeneous rovers (SRR, SRR2K) with four steered and driven wheels, arms with compliant
// wrists and F/T sensors, the beam, the four-sided structure and the storage.
//
// Physics, in short (details in world.cc and config/world.toml):
//   - wheel–sand contact: one contact per wheel from the height map (the wheel a sphere of its
//     actual radius on the chassis), Coulomb friction (Approx1), soft normal contact from a
//     physical spring/damper (erp = h·k/(h·k+c), cfm = 1/(h·k+c)), force-dependent slip along
//     and across the rolling direction (dContactSlip1/2, FDir1 = the axle, slip ∝ wheel speed so
//     that the slip *ratio* is set by traction), rolling resistance as the traction demand.
//   - wheels: the drive is the contact's surface velocity (dContactMotion2 = spin × actual
//     radius), capped by friction and by the drive torque (mu2 = torque limit / (r·N)); the
//     steering is a position servo with a rate limit; wheels wait for their steering before
//     they roll. No wheel bodies: QuickStep stays well conditioned (light wheels on hinge2
//     joints made the chassis and arm jitter by centimetres).
//   - per-run kinematic errors per rover: wheel-radius error (bias + seeded spread) and
//     steering offset; odometry integrates the encoders with the nominal radius.
//   - arm: a PR joint chassis–extension (prismatic x = extension servo; rotoide about the
//     vertical through the F/T sensor origin = the T_Z spring), a slider extension–wrist (lift
//     servo); the servos hold a rate-limited setpoint with stiff joint stops. Grip = a PU joint
//     wrist–beam at the grasp point (prismatic along the beam = the F_Y spring, universal = soft
//     roll/pitch springs); its joint feedback on the wrist, about the wrist centre (the sensor
//     origin), is the F/T reading: the wrench the beam exerts on the gripper.
//   - structure beams are static geoms; a free beam rests on them by contact. A beam's cone (a
//     square pad under each end) enters a hole (its contact with the lower beam is dropped) only
//     when within the capture tolerance of the hole, so a misaligned beam rests on its cone tips,
//     a cone height too high, and is not seated.
//
// Determinism: same WorldConfig and the same sequence of calls give bit-identical truth. The world
// uses QuickStep with fixed iterations, no threading, and ODE's random generator seeded from
// config.seed and saved/restored around every step (ODE's generator is process-global).
// Not thread safe: use one World per thread at most, and never two threads stepping worlds.
#pragma once

#include <cstdint>
#include <memory>

#include "rcc/core/plant.h"
#include "rcc/sim/world_config.h"

namespace rcc::sim {

class World final : public core::Plant {
 public:
  /// Builds the world for physics step physics_dt_s (the ERP/CFM of every spring depend on it)
  /// and lets it settle for config.solver.settle_time_s; time then restarts at 0.
  /// Throws core::ConfigError on an invalid config.
  World(const WorldConfig& config, double physics_dt_s);
  ~World() override;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void command_body_velocity(core::RoverId rover, const core::BodyVelocityCommand& command) override;
  void command_wheels(core::RoverId rover, const core::WheelCommand& command) override;
  void command_arm(core::RoverId rover, const core::ArmCommand& command) override;
  bool grip(core::RoverId rover) override;
  void release(core::RoverId rover) override;

  /// dt_s must equal the physics step given at construction (throws std::invalid_argument).
  void step(double dt_s) override;
  double time_s() const override;

  core::Wrench read_wrench(core::RoverId rover) override;
  core::WheelOdometry odometry(core::RoverId rover) const override;
  void reset_odometry(core::RoverId rover) override;

  core::Pose3 chassis_pose(core::RoverId rover) const override;
  std::vector<core::BeamState> beams() const override;
  core::PlantTruth truth() const override;

  // Beyond the plant interface: for tests, tools and the renderer.
  const WorldConfig& config() const;
  double physics_dt_s() const;
  /// Terrain height at (x, y), m (bilinear in the heightfield samples).
  double terrain_height(double x_m, double y_m) const;
  /// Where a beam of course `course` of the front wall sits when seated (beam frame to world).
  core::Pose3 structure_slot_pose(int course) const;
  /// Noiseless wrist wrench of one rover (sensor frame), as in truth().
  core::Wrench true_wrench(core::RoverId rover) const;
  /// Steps of physics run so far (including the settling run).
  std::int64_t step_count() const;
  /// Fault injection (simulation only): the wheel-sand friction of `rover` (both directions) is
  /// scaled by `scale` (clamped to [0, 1]) over [from_s, until_s) of simulated time: a slip
  /// burst. One window per rover; a later call replaces it.
  void set_traction_scale(core::RoverId rover, double scale, double from_s, double until_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// FNV-1a over every number of a truth sample, chained through `h`: the determinism fingerprint.
std::uint64_t hash_truth(const core::PlantTruth& truth, std::uint64_t h = 14695981039346656037ull);

}  // namespace rcc::sim
