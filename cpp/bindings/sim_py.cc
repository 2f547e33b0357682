// Bindings of rcc/sim and rcc/core/plant.h: the ODE world for tests, tools and benchmarks
// (declarations only).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "rcc/apps/sim_run_config.h"
#include "rcc/core/plant.h"
#include "rcc/sim/hardware_errors.h"
#include "rcc/sim/world.h"
#include "rcc/sim/world_config.h"

namespace py = pybind11;

namespace rcc::bindings {

void init_sim(py::module_& m) {
  using core::RoverId;
  py::enum_<RoverId>(m, "RoverId", "The two rovers: SRR (left, smaller) and SRR2K (right, larger)")
      .value("SRR", RoverId::kSrr)
      .value("SRR2K", RoverId::kSrr2k);

  py::class_<core::Pose3>(m, "Pose3", "A rigid pose: position (m) and body-to-world rotation")
      .def(py::init<>())
      .def_readwrite("position_m", &core::Pose3::position_m)
      .def_property_readonly("rotation", [](const core::Pose3& p) {
        return Eigen::Matrix3d(p.orientation.toRotationMatrix());
      }, "3×3 body-to-world rotation matrix")
      .def_property_readonly("quaternion_wxyz", [](const core::Pose3& p) {
        return Eigen::Vector4d(p.orientation.w(), p.orientation.x(), p.orientation.y(),
                               p.orientation.z());
      })
      .def("yaw_rad", &core::Pose3::yaw_rad);

  py::class_<core::BodyVelocityCommand>(m, "BodyVelocityCommand",
                                        "Chassis velocity in the rover frame, about its centre")
      .def(py::init<>())
      .def(py::init([](double vx_mps, double vy_mps, double yaw_rate_radps) {
             return core::BodyVelocityCommand{vx_mps, vy_mps, yaw_rate_radps};
           }),
           py::arg("vx_mps") = 0.0, py::arg("vy_mps") = 0.0, py::arg("yaw_rate_radps") = 0.0)
      .def_readwrite("vx_mps", &core::BodyVelocityCommand::vx_mps)
      .def_readwrite("vy_mps", &core::BodyVelocityCommand::vy_mps)
      .def_readwrite("yaw_rate_radps", &core::BodyVelocityCommand::yaw_rate_radps);

  py::class_<core::WheelCommand>(m, "WheelCommand", "Per-wheel steer (rad) and spin (rad/s): FL FR RL RR")
      .def(py::init<>())
      .def_readwrite("steer_rad", &core::WheelCommand::steer_rad)
      .def_readwrite("speed_radps", &core::WheelCommand::speed_radps);

  py::class_<core::ArmCommand>(m, "ArmCommand", "Arm targets relative to the carry pose (m)")
      .def(py::init<>())
      .def(py::init([](double lift_m, double extend_m) { return core::ArmCommand{lift_m, extend_m}; }),
           py::arg("lift_m") = 0.0, py::arg("extend_m") = 0.0)
      .def_readwrite("lift_m", &core::ArmCommand::lift_m)
      .def_readwrite("extend_m", &core::ArmCommand::extend_m);

  py::class_<core::WheelOdometry>(m, "WheelOdometry", "Pose from the wheels (nominal radius)")
      .def_readonly("x_m", &core::WheelOdometry::x_m)
      .def_readonly("y_m", &core::WheelOdometry::y_m)
      .def_readonly("yaw_rad", &core::WheelOdometry::yaw_rad)
      .def_readonly("distance_m", &core::WheelOdometry::distance_m)
      .def_readonly("wheel_angle_rad", &core::WheelOdometry::wheel_angle_rad)
      .def_readonly("steer_rad", &core::WheelOdometry::steer_rad)
      .def_readonly("arm_position_m", &core::WheelOdometry::arm_position_m);

  py::class_<core::BeamState>(m, "BeamState")
      .def_readonly("id", &core::BeamState::id)
      .def_readonly("where", &core::BeamState::where)
      .def_readonly("pose", &core::BeamState::pose)
      .def_readonly("seated", &core::BeamState::seated)
      .def_readonly("at_rest", &core::BeamState::at_rest)
      .def_readonly("course", &core::BeamState::course);

  py::class_<core::RoverTruth>(m, "RoverTruth")
      .def_readonly("chassis", &core::RoverTruth::chassis)
      .def_readonly("linear_velocity_mps", &core::RoverTruth::linear_velocity_mps)
      .def_readonly("angular_velocity_radps", &core::RoverTruth::angular_velocity_radps)
      .def_readonly("gripper", &core::RoverTruth::gripper)
      .def_readonly("wrist_wrench", &core::RoverTruth::wrist_wrench)
      .def_readonly("wrist_deflection", &core::RoverTruth::wrist_deflection)
      .def_readonly("gripping", &core::RoverTruth::gripping)
      .def_readonly("wheel_radius_error", &core::RoverTruth::wheel_radius_error)
      .def_readonly("steering_offset_rad", &core::RoverTruth::steering_offset_rad);

  py::class_<core::PlantTruth>(m, "PlantTruth", "Ground truth of the world (SIM_TRUTH)")
      .def_readonly("time_s", &core::PlantTruth::time_s)
      .def_readonly("rovers", &core::PlantTruth::rovers)
      .def_readonly("beams", &core::PlantTruth::beams)
      .def_readonly("kinetic_energy_j", &core::PlantTruth::kinetic_energy_j)
      .def_readonly("max_joint_force_n", &core::PlantTruth::max_joint_force_n);

  py::class_<sim::ContactEpisode>(m, "ContactEpisode",
                                  "A robot part or carried beam touching a wall or the rack, step after step")
      .def_readonly("body", &sim::ContactEpisode::body)
      .def_readonly("other", &sim::ContactEpisode::other)
      .def_readonly("start_s", &sim::ContactEpisode::start_s)
      .def_readonly("end_s", &sim::ContactEpisode::end_s)
      .def_readonly("steps", &sim::ContactEpisode::steps)
      .def_readonly("peak_force_n", &sim::ContactEpisode::peak_force_n)
      .def("__repr__", [](const sim::ContactEpisode& e) {
        return e.body + " on " + e.other + " " + core::format_value(e.start_s) + "-" +
               core::format_value(e.end_s) + " s, peak " + core::format_value(e.peak_force_n) + " N";
      });

  py::class_<sim::WorldConfig>(m, "WorldConfig", "[world]: the simulated world's parameters")
      .def(py::init<>())
      .def_readwrite("seed", &sim::WorldConfig::seed)
      .def_readwrite("start_grasped", &sim::WorldConfig::start_grasped)
      .def_readwrite("start_x_m", &sim::WorldConfig::start_x_m)
      .def_readwrite("start_y_m", &sim::WorldConfig::start_y_m)
      .def_readwrite("start_yaw_rad", &sim::WorldConfig::start_yaw_rad);

  py::class_<sim::World>(m, "World", "The ODE world behind the plant interface")
      .def(py::init<const sim::WorldConfig&, double>(), py::arg("config"), py::arg("physics_dt_s"))
      .def("command_body_velocity", &sim::World::command_body_velocity, py::arg("rover"),
           py::arg("command"))
      .def("command_wheels", &sim::World::command_wheels, py::arg("rover"), py::arg("command"))
      .def("command_arm", &sim::World::command_arm, py::arg("rover"), py::arg("command"))
      .def("grip", &sim::World::grip, py::arg("rover"))
      .def("release", &sim::World::release, py::arg("rover"))
      .def("step", &sim::World::step, py::arg("dt_s"))
      .def("step_n", [](sim::World& w, int n) {
             for (int i = 0; i < n; ++i) w.step(w.physics_dt_s());
           }, py::arg("n"), "n physics steps at the world's step", py::call_guard<py::gil_scoped_release>())
      .def("time_s", &sim::World::time_s)
      .def("read_wrench", &sim::World::read_wrench, py::arg("rover"))
      .def("true_wrench", &sim::World::true_wrench, py::arg("rover"))
      .def("joint_wrench", &sim::World::joint_wrench, py::arg("rover"))
      .def("odometry", &sim::World::odometry, py::arg("rover"))
      .def("reset_odometry", &sim::World::reset_odometry, py::arg("rover"))
      .def("chassis_pose", &sim::World::chassis_pose, py::arg("rover"))
      .def("beams", &sim::World::beams)
      .def("truth", &sim::World::truth)
      .def("physics_dt_s", &sim::World::physics_dt_s)
      .def("terrain_height", &sim::World::terrain_height, py::arg("x_m"), py::arg("y_m"))
      .def("furrow_heading_rad", &sim::World::furrow_heading_rad)
      .def("structure_slot_pose", &sim::World::structure_slot_pose, py::arg("course"))
      .def("step_count", &sim::World::step_count)
      .def("solver_failed_steps", &sim::World::solver_failed_steps)
      .def("drop_beam", &sim::World::drop_beam, py::arg("x_m"), py::arg("y_m"), py::arg("z_m"),
           py::arg("yaw_rad"), "A free beam at a pose (tests of seating and interlock); its id")
      .def("contacts", &sim::World::contacts, "Every contact episode of a robot or carried beam with a wall or the rack")
      .def("hardware_errors", &sim::World::hardware_errors, py::return_value_policy::copy,
           "The rovers' builds this world was built with ([world.errors])");

  m.def("make_world", [](const apps::SimRunConfig& config) {
        return std::make_unique<sim::World>(config.world, config.timing.physics_dt_s);
      }, py::arg("config"), "The world from a loaded RccConfig ([world], timing.physics_dt_s)");
  m.def("world_config_of", [](const apps::SimRunConfig& config) { return config.world; },
        py::arg("config"), "A copy of the [world] section of a loaded RccConfig");
  // The rovers' builds: for tests, the calibration's simulated rig and truth reports only
  // (rcc/sim/hardware_errors.h; tests/python/test_belief_truth.py keeps the supervisor's decisions off them).
  py::class_<sim::RoverHardwareErrors>(m, "RoverHardwareErrors", "One rover's drawn build errors")
      .def_readonly("camera_x_m", &sim::RoverHardwareErrors::camera_x_m)
      .def_readonly("camera_y_m", &sim::RoverHardwareErrors::camera_y_m)
      .def_readonly("camera_z_m", &sim::RoverHardwareErrors::camera_z_m)
      .def_readonly("camera_roll_rad", &sim::RoverHardwareErrors::camera_roll_rad)
      .def_readonly("camera_pitch_rad", &sim::RoverHardwareErrors::camera_pitch_rad)
      .def_readonly("camera_yaw_rad", &sim::RoverHardwareErrors::camera_yaw_rad)
      .def_readonly("baseline_fraction", &sim::RoverHardwareErrors::baseline_fraction)
      .def_readonly("focal_length_fraction", &sim::RoverHardwareErrors::focal_length_fraction)
      .def_readonly("force_gain", &sim::RoverHardwareErrors::force_gain)
      .def_readonly("torque_gain", &sim::RoverHardwareErrors::torque_gain)
      .def_readonly("wheel_radius_fraction", &sim::RoverHardwareErrors::wheel_radius_fraction)
      .def_readonly("lever_arm_m", &sim::RoverHardwareErrors::lever_arm_m)
      .def_readonly("arm_reach_m", &sim::RoverHardwareErrors::arm_reach_m)
      .def_readonly("gripper_offset_y_m", &sim::RoverHardwareErrors::gripper_offset_y_m)
      .def_readonly("carry_height_m", &sim::RoverHardwareErrors::carry_height_m);
  py::class_<sim::SiteErrors>(m, "SiteErrors", "Where the storage and the structure stand against the site map (m, rad)")
      .def_readonly("storage_x_m", &sim::SiteErrors::storage_x_m)
      .def_readonly("storage_y_m", &sim::SiteErrors::storage_y_m)
      .def_readonly("storage_yaw_rad", &sim::SiteErrors::storage_yaw_rad)
      .def_readonly("structure_x_m", &sim::SiteErrors::structure_x_m)
      .def_readonly("structure_y_m", &sim::SiteErrors::structure_y_m)
      .def_readonly("structure_yaw_rad", &sim::SiteErrors::structure_yaw_rad);
  py::class_<sim::HardwareErrors>(m, "HardwareErrors", "Both rovers' drawn build errors and the site's ([world.errors])")
      .def_readonly("drawn", &sim::HardwareErrors::drawn)
      .def_readonly("site", &sim::HardwareErrors::site)
      .def("of", &sim::HardwareErrors::of, py::arg("rover"), py::return_value_policy::copy);
  m.def("hardware_errors", [](const apps::SimRunConfig& config) {
        return sim::draw_hardware_errors(config.world.errors);
      }, py::arg("config"), "The rovers' builds drawn from [world.errors] of a loaded RccConfig");
  m.def("camera_as_built", [](const apps::SimRunConfig& config, RoverId rover) {
        return sim::camera_as_built(config.cameras.of(core::rover_name(rover)),
                                    sim::draw_hardware_errors(config.world.errors), rover);
      }, py::arg("config"), py::arg("rover"), "A rover's camera as built (the renderer's camera)");
  m.def("hash_truth", &sim::hash_truth, py::arg("truth"), py::arg("h") = 14695981039346656037ull,
        "FNV-1a of a truth sample chained through h (determinism fingerprint)");
}

}  // namespace rcc::bindings
