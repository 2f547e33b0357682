// The simulated world in ODE behind core::Plant: the sand pit (seeded heightfield), the two
// heterogeneous rovers (SRR, SRR2K) with four steered and driven wheels, arms with compliant
// wrists and F/T sensors, the beam, the four-sided structure and the storage.
//
// Physics, in short (details in world.cc and config/world.toml):
//   - wheel–sand contact: Coulomb friction (Approx1 pyramid), soft normal contact from a physical
//     spring/damper (erp = h·k/(h·k+c), cfm = 1/(h·k+c)), force-dependent slip along and across
//     the rolling direction (dContactSlip1/2, FDir1 = the axle), rolling resistance.
//   - wheels: hinge2 (steer, spin); steering position servo with rate and torque limits; spin
//     velocity servo with torque limit. Per-run wheel-radius error and steering offset per rover.
//   - arm: vertical lift slider and forward extension slider, position servos; the wrist is a PR
//     joint (slide along the beam = F_Y spring, twist about vertical = T_Z spring) and a universal
//     joint (roll/pitch springs), all pivoting at the F/T sensor origin; grip = a fixed joint
//     gripper–beam, whose joint feedback is the sensor reading (wrench of the beam on the gripper).
//   - structure beams are static geoms; a free beam rests on them by contact. A beam's cone enters
//     a hole (its contact with the lower beam is dropped) only when within the capture tolerance
//     of the hole, so a misaligned beam rests on its cone tips and is not seated.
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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// FNV-1a over every number of a truth sample, chained through `h`: the determinism fingerprint.
std::uint64_t hash_truth(const core::PlantTruth& truth, std::uint64_t h = 14695981039346656037ull);

}  // namespace rcc::sim
