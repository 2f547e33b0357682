// The ODE world (see world.h for the physics summary, world_impl.h for the rooms): construction,
// the step, the truth, and the World facade.
#include "rcc/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "world_impl.h"

namespace rcc::sim {

using core::RoverId;
using detail::soft;
using detail::to_eigen;
using Eigen::Vector3d;

namespace {

/// A height band [shortest, longest] of section `key` (world.terrain, world.furrows) must be
/// sampled at least twice per shortest wavelength and not be inverted.
void check_wavelength_band(const std::string& key, double shortest_m, double longest_m,
                           double resolution_m) {
  if (shortest_m < 2.0 * resolution_m) {
    throw core::ConfigError(key + ".shortest_wavelength_m = " + core::format_value(shortest_m) +
                            ": accepted at least 2 × world.terrain.resolution_m = " +
                            core::format_value(2.0 * resolution_m) + " m (the sampling limit)");
  }
  if (longest_m < shortest_m) {
    throw core::ConfigError(key + ".longest_wavelength_m = " + core::format_value(longest_m) +
                            ": accepted at least " + key + ".shortest_wavelength_m = " +
                            core::format_value(shortest_m) + " m");
  }
}

void check_cross_field(const WorldConfig& c) {
  const TerrainConfig& t = c.terrain;
  check_wavelength_band("world.terrain", t.shortest_wavelength_m, t.longest_wavelength_m, t.resolution_m);
  const FurrowConfig& f = c.furrows;
  check_wavelength_band("world.furrows", f.shortest_wavelength_m, f.longest_wavelength_m, t.resolution_m);
  if (c.ruts.depth_m > c.ruts.max_depth_m) {
    throw core::ConfigError("world.ruts.depth_m = " + core::format_value(c.ruts.depth_m) +
                            ": accepted at most world.ruts.max_depth_m = " +
                            core::format_value(c.ruts.max_depth_m) + " m (a pass cannot sink past the saturation)");
  }
}

bool is_power_of_ten(std::int64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

}  // namespace

World::Impl::Impl(const WorldConfig& config, double physics_dt)
    : errors(draw_hardware_errors(config.errors)), cfg(config), dt(physics_dt) {
  core::validate_fields(cfg, "world");
  check_cross_field(cfg);
  cfg = as_built(config, errors);
  if (!(physics_dt > 0.0) || physics_dt > 0.02) {
    throw core::ConfigError("physics_dt_s = " + core::format_value(physics_dt) +
                            ": accepted (0, 0.02] s");
  }
  detail::init_ode_for_this_thread();
  const std::uint64_t seed = static_cast<std::uint64_t>(cfg.seed);
  ode_seed = static_cast<unsigned long>(detail::mix_seed(seed, detail::kStreamOde) & 0xffffffffull);

  world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -cfg.solver.gravity_mps2);
  direct_stepper = cfg.solver.stepper == "direct";
  rest_slip_speed_mps = direct_stepper ? cfg.solver.direct_rest_slip_speed_mps : 0.0;
  dWorldSetQuickStepNumIterations(world, cfg.solver.quickstep_iterations);
  dWorldSetQuickStepW(world, cfg.solver.sor_w);
  joint_rows = soft(cfg.solver.joint_stiffness_n_per_m, cfg.solver.joint_damping_ns_per_m, dt);
  dWorldSetERP(world, joint_rows.erp);
  dWorldSetCFM(world, joint_rows.cfm);
  dWorldSetContactSurfaceLayer(world, 0.0005);
  dWorldSetContactMaxCorrectingVel(world, 0.5);
  dynamic_space = dSimpleSpaceCreate(nullptr);
  static_space = dSimpleSpaceCreate(nullptr);
  robot_space = dSimpleSpaceCreate(nullptr);
  contacts = dJointGroupCreate(0);

  const TerrainConfig& t = cfg.terrain;
  wheel_contact = soft(t.contact_stiffness_n_per_m, t.contact_damping_ns_per_m, dt);
  beam_contact = soft(2.0e5, 2.0e3, dt);
  const WristConfig& w = cfg.wrist;
  wrist_yaw = soft(w.yaw_stiffness_nm_per_rad, w.yaw_damping_nms_per_rad, dt);
  wrist_lateral = soft(w.lateral_stiffness_n_per_m, w.lateral_damping_ns_per_m, dt);
  wrist_tilt = soft(w.tilt_stiffness_nm_per_rad, w.tilt_damping_nms_per_rad, dt);
  arm_servo = joint_rows;

  build_terrain(detail::mix_seed(seed, detail::kStreamTerrain),
                detail::mix_seed(seed, detail::kStreamFurrows),
                detail::mix_seed(seed, detail::kStreamFurrowHeading));
  soil = std::make_unique<detail::SoilMap>(cfg.soil, t.size_m,
                                           detail::mix_seed(seed, detail::kStreamSoil));
  build_rovers(detail::mix_seed(seed, detail::kStreamKinematic),
               detail::mix_seed(seed, detail::kStreamDriveRipple));
  for (int r = 0; r < core::kRoverCount; ++r) {
    // The cell's zero offset is the cell's (its build, hardware_seed): a world reset keeps it, as
    // the paper's repetitions keep the sensor and its references (§4.1). Drift and noise: the world's.
    const auto cell = static_cast<std::uint64_t>(cfg.errors.hardware_seed);
    rovers[static_cast<std::size_t>(r)].sensor = std::make_unique<detail::FtSensor>(
        cfg.ft_sensor, detail::mix_seed(cell, detail::kStreamSensorBias + 100 * r),
        detail::mix_seed(seed, r == 0 ? detail::kStreamSensorNoiseSrr : detail::kStreamSensorNoiseSrr2k));
    if (errors.drawn) {
      const RoverHardwareErrors& e = errors.rovers[static_cast<std::size_t>(r)];
      rovers[static_cast<std::size_t>(r)].sensor->set_gain(e.force_gain, e.torque_gain);
    }
    detail::Gaussian bias(detail::mix_seed(seed, detail::kStreamGyro + 100 * r));
    rovers[static_cast<std::size_t>(r)].gyro_bias_radps = cfg.gyro.bias_sigma_radps * bias.normal();
    rovers[static_cast<std::size_t>(r)].gyro_noise =
        std::make_unique<detail::Gaussian>(detail::mix_seed(seed, detail::kStreamGyro + 100 * r + 1));
  }
  build_structure();
  build_storage();
  if (cfg.start_grasped) build_carried_beam();

  const int settle_steps = static_cast<int>(std::lround(cfg.solver.settle_time_s / dt));
  for (int i = 0; i < settle_steps; ++i) step_once();
  // The team starts "in formation with forces and torques minimized" (§4.1): the wrist springs
  // are re-zeroed at the settled pose, so the landing's locked-in twist (held by the wheels'
  // static friction) does not relax into a drift once the wheels roll.
  relax_wrists();
  for (int i = 0; i < settle_steps / 4; ++i) step_once();
  time = 0.0;
  for (int r = 0; r < core::kRoverCount; ++r) reset_odometry(r);
  // The pit is raked under the settled team: the ruts start here, and the settling is the same
  // doubles with them or without.
  if (cfg.ruts.depth_m > 0.0) {
    ruts = std::make_unique<detail::RutMap>(cfg.ruts, height->samples(), height->spacing_m(), height->size_m());
  }
}

World::Impl::~Impl() {
  if (contacts) dJointGroupDestroy(contacts);
  for (Rover& rv : rovers) {
    for (Wheel& wh : rv.wheels) {
      if (wh.geom) dGeomDestroy(wh.geom);
    }
  }
  if (robot_space) dSpaceDestroy(robot_space);
  if (static_space) dSpaceDestroy(static_space);  // destroys its geoms
  if (dynamic_space) dSpaceDestroy(dynamic_space);
  if (hf_data) dGeomHeightfieldDataDestroy(hf_data);
  if (world) dWorldDestroy(world);  // destroys bodies and joints
}

void World::Impl::build_terrain(std::uint64_t seed, std::uint64_t furrow_seed,
                                std::uint64_t heading_seed) {
  const TerrainConfig& t = cfg.terrain;
  std::vector<detail::Pad> pads = {{cfg.structure.x_m, cfg.structure.y_m, t.pad_radius_m},
                                   {cfg.storage.x_m, cfg.storage.y_m, t.pad_radius_m}};
  FurrowConfig furrows = cfg.furrows;  // this pit's: its heading drawn from the seed
  furrows.heading_rad = furrow_heading = detail::furrow_heading_rad(cfg.furrows, heading_seed);
  height = std::make_unique<detail::HeightMap>(t, furrows, seed, furrow_seed, pads);
  const int n = height->samples();
  // ODE's heightfield is y-up, width along local x, depth along local z; rotated +90° about x
  // so local y -> world z and local z -> world -y. Sample (i along x, k along depth) is at
  // world (-S/2 + i·d, S/2 - k·d). Only beams collide with it (the wheels use the height map).
  hf_samples.resize(static_cast<std::size_t>(n) * n);
  for (int k = 0; k < n; ++k) {
    const int iy = n - 1 - k;
    for (int i = 0; i < n; ++i) hf_samples[static_cast<std::size_t>(k) * n + i] = height->at(i, iy);
  }
  hf_data = dGeomHeightfieldDataCreate();
  const double size = height->spacing_m() * (n - 1);
  dGeomHeightfieldDataBuildDouble(hf_data, hf_samples.data(), 0, size, size, n, n, 1.0, 0.0, 1.0, 0);
  double lo = 0, hi = 0;
  for (dReal v : hf_samples) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  dGeomHeightfieldDataSetBounds(hf_data, lo - 0.01, hi + 0.01);
  terrain = dCreateHeightfield(static_space, hf_data, 1);
  dMatrix3 r;
  dRFromAxisAndAngle(r, 1, 0, 0, M_PI / 2.0);
  dGeomSetRotation(terrain, r);
  dGeomSetData(terrain, &terrain_info);
}

void World::Impl::step_once() {
  detail::init_ode_for_this_thread();
  for (Rover& rv : rovers) {
    apply_wheels(rv);
    rolling_resistance(rv);
    apply_arm_servos(rv);
  }
  // The wheel contacts go to QuickStep in the reverse order every other step. Its projected
  // Gauss-Seidel sweep, stopped after 40 iterations, splits a rover's traction unevenly between
  // the wheels it visits first and last; with the force-dependent slip that is a left/right
  // speed difference, and both chassis crept clockwise at 0.09 mrad/s on flat, error-free sand
  // (a steady +0.7 N·m of wrist twist over a 150 s drive). Alternating the order cancels the
  // bias step to step: -0.4 to -0.7 mrad in 60 s, against -0.1 converged at 150 iterations
  // (tools/solver_convergence.py prints the creep; docs/world.md). Deterministic: step parity.
  const bool reversed = steps % 2 == 1;
  for (int r = 0; r < core::kRoverCount; ++r) {
    for (int k = 0; k < core::kWheelCount; ++k) wheel_contacts(r, reversed ? core::kWheelCount - 1 - k : k);
  }
  dSpaceCollide(dynamic_space, this, &near_callback);
  dSpaceCollide2(reinterpret_cast<dGeomID>(dynamic_space), reinterpret_cast<dGeomID>(static_space),
                 this, &near_callback);
  collide_robots();  // last: a step without robot contacts is the step it was without them
  dRandSetSeed(ode_seed);
  if (direct_stepper) {
    const std::int64_t before = detail::lcp_failure_counter();
    dWorldStep(world, dt);
    if (detail::lcp_failure_counter() != before) {
      ++solver_failed_steps;
      // Said, not hidden: the 1st, 10th, 100th, ... failure goes to stderr with the step.
      if (is_power_of_ten(solver_failed_steps)) {
        std::fprintf(stderr, "rcc sim: ODE's direct LCP failed on step %lld (%lld failed steps so far; "
                     "the rows it had not solved were zeroed)\n",
                     static_cast<long long>(steps), static_cast<long long>(solver_failed_steps));
      }
    }
  } else {
    dWorldQuickStep(world, dt);
  }
  ode_seed = dRandGetSeed();
  close_contact_step();
  dJointGroupEmpty(contacts);
  time += dt;
  ++steps;
  update_odometry();
  update_deflection_rates();
  if (ruts) compact_ruts();
  max_joint_force = 0.0;
  for (const Rover& rv : rovers) {
    max_joint_force = std::max(max_joint_force, to_eigen(rv.lift_feedback.f1).norm());
    if (rv.grasp) max_joint_force = std::max(max_joint_force, to_eigen(rv.grasp_feedback.f1).norm());
  }
}

void World::Impl::update_deflection_rates() {
  if (!cfg.wrist.reading_includes_damping) return;  // only the reading's damper term uses them
  for (int r = 0; r < core::kRoverCount; ++r) {
    Rover& rv = rovers[static_cast<std::size_t>(r)];
    const Eigen::Vector2d d = wrist_deflection(r);
    rv.deflection_rate = rv.grasp && rv.deflection_known ? Eigen::Vector2d((d - rv.last_deflection) / dt)
                                                         : Eigen::Vector2d::Zero();
    rv.last_deflection = d;
    rv.deflection_known = rv.grasp != nullptr;
  }
}

core::PlantTruth World::Impl::truth() const {
  core::PlantTruth t;
  t.time_s = time;
  double energy = 0.0;
  for (int r = 0; r < core::kRoverCount; ++r) {
    const Rover& rv = rovers[static_cast<std::size_t>(r)];
    core::RoverTruth& rt = t.rovers[static_cast<std::size_t>(r)];
    rt.chassis = detail::pose_of(rv.chassis);
    rt.linear_velocity_mps = to_eigen(dBodyGetLinearVel(rv.chassis));
    rt.angular_velocity_radps = to_eigen(dBodyGetAngularVel(rv.chassis));
    rt.gripper = detail::pose_of(rv.wrist);
    rt.wrist_wrench = wrist_wrench(r);
    rt.wrist_deflection = wrist_deflection(r);
    rt.gripping = rv.grasp != nullptr;
    rt.wheel_radius_error = rv.radius_error;
    rt.steering_offset_rad = rv.steer_offset_rad;
    for (dBodyID b : {rv.chassis, rv.extension, rv.wrist}) energy += kinetic_energy(b);
  }
  for (const auto& b : beams) {
    t.beams.push_back(beam_state(*b));
    if (b->body && dBodyIsEnabled(b->body)) energy += kinetic_energy(b->body);
  }
  t.kinetic_energy_j = energy;
  t.max_joint_force_n = max_joint_force;
  t.contacts.reserve(contact_log.size());
  for (const ContactEpisode& e : contact_log) t.contacts.push_back({e.body, e.other, e.start_s, e.peak_force_n});
  return t;
}

double World::Impl::kinetic_energy(dBodyID b) {
  dMass m;
  dBodyGetMass(b, &m);
  const Vector3d v = to_eigen(dBodyGetLinearVel(b));
  const Eigen::Matrix3d R = detail::rotation_of(b);
  const Vector3d w = R.transpose() * to_eigen(dBodyGetAngularVel(b));
  Eigen::Matrix3d I;
  I << m.I[0], m.I[1], m.I[2], m.I[4], m.I[5], m.I[6], m.I[8], m.I[9], m.I[10];
  return 0.5 * m.mass * v.squaredNorm() + 0.5 * w.dot(I * w);
}

// ------------------------------------------------------------------ World

namespace {
int index_of(RoverId rover) {
  const int r = static_cast<int>(rover);
  if (r < 0 || r >= core::kRoverCount) throw std::invalid_argument("unknown rover id " + std::to_string(r));
  return r;
}
}  // namespace

World::World(const WorldConfig& config, double physics_dt_s)
    : impl_(std::make_unique<Impl>(config, physics_dt_s)) {}
World::~World() = default;

void World::command_body_velocity(RoverId rover, const core::BodyVelocityCommand& command) {
  impl_->set_body_velocity(index_of(rover), command);
}
void World::command_wheels(RoverId rover, const core::WheelCommand& command) {
  impl_->set_wheels(index_of(rover), command);
}
void World::command_arm(RoverId rover, const core::ArmCommand& command) {
  impl_->rovers[static_cast<std::size_t>(index_of(rover))].arm_target = command;
}
bool World::grip(RoverId rover) { return impl_->grip(index_of(rover)); }
void World::release(RoverId rover) { impl_->release(index_of(rover)); }

void World::step(double dt_s) {
  if (std::abs(dt_s - impl_->dt) > 1e-12) {
    throw std::invalid_argument("World::step(" + core::format_value(dt_s) +
                                "): the world was built for physics_dt_s = " +
                                core::format_value(impl_->dt));
  }
  impl_->step_once();
}
double World::time_s() const { return impl_->time; }

void World::set_traction_scale(RoverId rover, double scale, double from_s, double until_s) {
  detail::Rover& rv = impl_->rovers[static_cast<std::size_t>(index_of(rover))];
  rv.traction_scale = std::clamp(scale, 0.0, 1.0);
  rv.traction_from_s = from_s;
  rv.traction_until_s = until_s;
}

core::Wrench World::read_wrench(RoverId rover) { return impl_->read_wrench(index_of(rover)); }
core::WheelOdometry World::odometry(RoverId rover) const {
  return impl_->rovers[static_cast<std::size_t>(index_of(rover))].odom;
}
void World::reset_odometry(RoverId rover) { impl_->reset_odometry(index_of(rover)); }
core::Pose3 World::chassis_pose(RoverId rover) const {
  return detail::pose_of(impl_->rovers[static_cast<std::size_t>(index_of(rover))].chassis);
}
std::vector<core::BeamState> World::beams() const {
  std::vector<core::BeamState> out;
  for (const auto& b : impl_->beams) out.push_back(impl_->beam_state(*b));
  return out;
}
core::PlantTruth World::truth() const { return impl_->truth(); }
const WorldConfig& World::config() const { return impl_->cfg; }
const HardwareErrors& World::hardware_errors() const { return impl_->errors; }
double World::physics_dt_s() const { return impl_->dt; }
double World::terrain_height(double x_m, double y_m) const { return impl_->sand(x_m, y_m); }
double World::furrow_heading_rad() const { return impl_->furrow_heading; }
core::Pose3 World::structure_slot_pose(int course) const { return impl_->wall_pose(0, course); }
core::Wrench World::true_wrench(RoverId rover) const { return impl_->wrist_wrench(index_of(rover)); }
core::Wrench World::joint_wrench(RoverId rover) const { return impl_->joint_wrench(index_of(rover)); }
std::int64_t World::step_count() const { return impl_->steps; }
std::int64_t World::solver_failed_steps() const { return impl_->solver_failed_steps; }
const std::vector<ContactEpisode>& World::contacts() const { return impl_->contact_log; }
int World::drop_beam(double x_m, double y_m, double z_m, double yaw_rad) {
  core::Pose3 pose;
  pose.position_m = Vector3d(x_m, y_m, z_m);
  pose.orientation = Eigen::Quaterniond(detail::yaw_matrix(yaw_rad));
  return impl_->add_beam(pose, true, "free").id;
}

namespace {
void mix(std::uint64_t& h, double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int i = 0; i < 8; ++i) {
    h ^= (bits >> (8 * i)) & 0xffu;
    h *= 1099511628211ull;
  }
}
void mix(std::uint64_t& h, const core::Pose3& p) {
  for (int k = 0; k < 3; ++k) mix(h, p.position_m[k]);
  mix(h, p.orientation.w());
  mix(h, p.orientation.x());
  mix(h, p.orientation.y());
  mix(h, p.orientation.z());
}
}  // namespace

std::uint64_t hash_truth(const core::PlantTruth& t, std::uint64_t h) {
  mix(h, t.time_s);
  for (const core::RoverTruth& r : t.rovers) {
    mix(h, r.chassis);
    mix(h, r.gripper);
    for (int k = 0; k < 3; ++k) {
      mix(h, r.linear_velocity_mps[k]);
      mix(h, r.angular_velocity_radps[k]);
      mix(h, r.wrist_wrench.force_n[k]);
      mix(h, r.wrist_wrench.torque_nm[k]);
    }
    mix(h, r.wrist_deflection[0]);
    mix(h, r.wrist_deflection[1]);
  }
  for (const core::BeamState& b : t.beams) {
    mix(h, b.pose);
    mix(h, b.seated ? 1.0 : 0.0);
  }
  mix(h, t.kinetic_energy_j);
  return h;
}

}  // namespace rcc::sim
