// The simulated world in ODE behind core::Plant: the sand pit (seeded heightfield), the two
// heterogeneous rovers (SRR, SRR2K) with four steered and driven wheels, arms with compliant
// wrists and F/T sensors, the beam, the four-sided structure and the storage.
//
// Physics, in rooms (each file's header comment states its law; docs/world.md the reasoning
// and the calibration):
//   terrain    cpp/sim/src/terrain.*   the pit's power-law roughness and the sand's looseness
//   rover      cpp/sim/src/rover.cc    chassis, wheels (no bodies), steering servos, drive
//                                      ripple, kinematic errors, odometry
//   arm, wrist cpp/sim/src/arm.cc      arm servos, the compliant wrist (T_Z twist spring, F_Y
//                                      slide spring, soft tilt), grip; the wrench from the
//                                      springs' deflection
//   F/T sensor cpp/sim/src/ft_sensor.* a Mini45-class cell: bias, drift, noise density,
//                                      quantisation, range
//   beams      cpp/sim/src/beams.cc    beams, the structure, the storage, seating
//   contacts   cpp/sim/src/contact.cc  wheel–sand (envelope, soil-dependent slip, sinkage and
//                                      rolling resistance) and beam–anything
// Every random draw comes from config.seed (cpp/sim/src/random.h), but the rovers' builds and
// their F/T cells' zero offsets: from config.errors.hardware_seed (rcc/sim/hardware_errors.h), so
// a world reset keeps the same rovers and sensors.
//
// Determinism: same WorldConfig and the same sequence of calls give bit-identical truth. The world
// uses ODE's direct step (or QuickStep with fixed iterations), no threading, and ODE's random
// generator seeded from config.seed and saved/restored around every step (ODE's generator is
// process-global).
// Not thread safe: use one World per thread at most, and never two threads stepping worlds.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rcc/core/fault_port.h"
#include "rcc/core/plant.h"
#include "rcc/sim/hardware_errors.h"
#include "rcc/sim/world_config.h"

namespace rcc::sim {

/// One contact episode between a robot part or a carried beam and a wall or the rack: the same
/// pair of geoms touching on consecutive physics steps. Names: "srr/chassis", "srr2k/wheel2",
/// "srr/arm", "srr/wrist", "beam3/box", "beam3/cone1" (a beam gripped by a rover when the contact
/// began); "wall1/course0" (a structure beam), "wall0/placed" (a free beam seated on a wall),
/// "rack/support0" (a storage support).
struct ContactEpisode {
  std::string body;          // the robot part or the carried beam's part
  std::string other;         // the wall or rack part
  double start_s = 0.0;      // simulated time of the first step in contact
  double end_s = 0.0;        // of the last
  std::int64_t steps = 0;    // physics steps in contact
  double peak_force_n = 0.0; // largest contact force on one step (sum over the pair's points)
};

class World final : public core::Plant, public core::FaultPort {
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
  core::FaultPort* fault_port() noexcept override { return this; }

  /// Fault injection (core::FaultPort): the wheel-sand friction of `rover` (both directions) is
  /// scaled by `scale` (clamped to [0, 1]) over [from_s, until_s) of simulated time: a slip
  /// burst. One window per rover; a later call replaces it.
  void set_traction_scale(core::RoverId rover, double scale, double from_s, double until_s) override;

  // Beyond the plant interface: for tests, tools and the renderer.
  /// The world as built: the given config with its rovers' drawn arm and wheel errors.
  const WorldConfig& config() const;
  /// The rovers' builds drawn from config.errors (hardware_errors.h): for tests and truth reports.
  const HardwareErrors& hardware_errors() const;
  double physics_dt_s() const;
  /// Terrain height at (x, y), m (bilinear in the heightfield samples), less the wheels' ruts
  /// there (world.ruts): the sand the wheels stand on.
  double terrain_height(double x_m, double y_m) const;
  /// The direction this pit's furrows run (rad from world x): heading_rad + its drawn deviation.
  double furrow_heading_rad() const;
  /// Where a beam of course `course` of the front wall sits when seated (beam frame to world).
  core::Pose3 structure_slot_pose(int course) const;
  /// Noiseless wrist wrench of one rover (sensor frame), as in truth(): F_Y and T_Z from the
  /// wrist springs' deflection.
  core::Wrench true_wrench(core::RoverId rover) const;
  /// The same wrench as ODE's joint feedback reports it (the solver's unconverged answer): for
  /// tests that compare the two.
  core::Wrench joint_wrench(core::RoverId rover) const;
  /// Steps of physics run so far (including the settling run).
  std::int64_t step_count() const;
  /// Of those, the steps on which the direct stepper's LCP failed (ODE's "LCP internal error":
  /// it zeroes the rows it had not solved). Always 0 with QuickStep.
  std::int64_t solver_failed_steps() const;
  /// A free beam (as one placed or dropped) at (x, y, z) turned yaw_rad about z, its long axis
  /// along the turned y: for tests of seating and interlock. Returns its id.
  int drop_beam(double x_m, double y_m, double z_m, double yaw_rad);
  /// Every contact episode so far between a robot (wheels, chassis, arm links, wrists) or a
  /// carried beam and a wall (the structure's beams) or the rack (the storage's supports), in the
  /// order they began (contacts during the settling run included).
  const std::vector<ContactEpisode>& contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// FNV-1a over every number of a truth sample, chained through `h`: the determinism fingerprint.
std::uint64_t hash_truth(const core::PlantTruth& truth, std::uint64_t h = 14695981039346656037ull);

}  // namespace rcc::sim
