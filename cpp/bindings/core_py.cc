// Bindings of rcc/core (declarations only): the follower's PI velocity law (Eq. 4-7), the
// formation errors (Eq. 5, 6) and their sign table (Fig. 4), the F/T averager, the safety monitor
// and the parameter structs. Velocities are in m/s, forces in N, torques in N·m, except the
// PiGainsConfig fields, which are in cm/s as in config/rcc.toml.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "rcc/core/control_config.h"
#include "rcc/core/correction_sign.h"
#include "rcc/core/follower_velocity.h"
#include "rcc/core/formation_error.h"
#include "rcc/core/ft_averager.h"
#include "rcc/core/params.h"
#include "rcc/core/pi_velocity.h"
#include "rcc/core/team_config.h"
#include "rcc/core/safety_monitor.h"
#include "rcc/core/wrench.h"

namespace py = pybind11;

namespace rcc::bindings {
namespace {

constexpr auto kCopy = py::return_value_policy::copy;

void init_params(py::module_& m) {
  py::class_<core::PiGainsConfig>(m, "PiGainsConfig",
                                  "Gains of one PI velocity law (Eq. 4, 7), in (cm/s) per error_unit")
      .def(py::init<>(), "Zero gains, error unit N·m; see paper_drive_gains()/paper_crab_gains()")
      .def_readwrite("kp_cmps_per_unit", &core::PiGainsConfig::kp_cmps_per_unit,
                     "K_P, (cm/s) per error_unit (the paper's: lbf·in for drive, lbf for crab)")
      .def_readwrite("ki_cmps_per_unit", &core::PiGainsConfig::ki_cmps_per_unit,
                     "K_I, (cm/s) per unit of accumulated error")
      .def_readwrite("integral_max", &core::PiGainsConfig::integral_max,
                     "ΣE_MAX, in error_unit (sum of per-tick errors)")
      .def_readwrite("max_step_cmps", &core::PiGainsConfig::max_step_cmps,
                     "ΔV_MAX of Eq. 7, cm/s per action tick")
      .def_readwrite("base_speed_cmps", &core::PiGainsConfig::base_speed_cmps, "V_B, cm/s")
      .def_property_readonly(
          "error_unit", [](const core::PiGainsConfig& g) { return std::string(g.error_unit.key); },
          "the gains' error unit, as in the TOML keys: \"lbfin\" / \"lbf\" (the paper's), \"nm\" / \"n\"")
      .def_property_readonly(
          "error_unit_si", [](const core::PiGainsConfig& g) { return g.error_unit.si_per_unit; },
          "one error_unit in N·m (drive) or N (crab)");
  m.def("paper_drive_gains", &core::paper_drive_gains,
        "Drive gains of §3.2.2: K_P 0.4, K_I 0, ΣE_MAX 0");
  m.def("paper_crab_gains", &core::paper_crab_gains,
        "Crab gains of §3.2.2: K_P 0.6, K_I 0.05, ΣE_MAX 6");

  py::class_<core::ControlConfig>(m, "ControlConfig", "[control]: the follower's velocity laws")
      .def(py::init<>(), "The paper's gains")
      .def_readwrite("formation", &core::ControlConfig::formation,
                     "the formation law a command leaves to the config: \"paper\" or \"steering\"")
      .def_readwrite("drive", &core::ControlConfig::drive, "[control.drive], error E_D in N·m")
      .def_readwrite("crab", &core::ControlConfig::crab, "[control.crab], error E_C in N")
      .def_readwrite("lateral_force_lever_arm_m", &core::ControlConfig::lateral_force_lever_arm_m,
                     "l of T_FY = l·F_Y (m): x from the F/T sensor origin to the grasp point");
  py::class_<core::SafetyConfig>(m, "SafetyConfig", "[safety]: the stop-on-threshold monitor")
      .def(py::init<>(), "The paper's thresholds")
      .def_readwrite("max_torque_z_nm", &core::SafetyConfig::max_torque_z_nm, "|T_Z| limit, N·m")
      .def_readwrite("max_force_y_n", &core::SafetyConfig::max_force_y_n, "|F_Y| limit, N")
      .def_readwrite("sustain_samples", &core::SafetyConfig::sustain_samples,
                     "consecutive over-limit samples that latch a stop")
      .def_readwrite("stuck_samples", &core::SafetyConfig::stuck_samples,
                     "identical consecutive samples that latch a stop (0 = off)")
      .def_readwrite("stale_samples", &core::SafetyConfig::stale_samples,
                     "F/T periods without a sample that latch a stop");
  py::class_<core::LinkConfig>(m, "LinkConfig", "[link]: the inter-rover radio and clocks")
      .def(py::init<>())
      .def_readwrite("latency_s", &core::LinkConfig::latency_s, "one-way delay, s")
      .def_readwrite("loss_probability", &core::LinkConfig::loss_probability, "per message")
      .def_readwrite("clock_offset_s", &core::LinkConfig::clock_offset_s, "follower clock offset, s")
      .def_readwrite("clock_drift_ppm", &core::LinkConfig::clock_drift_ppm, "follower clock rate error, ppm");
  py::class_<core::TimingConfig>(m, "TimingConfig", "[timing]: the fixed rates")
      .def(py::init<>(), "200 Hz physics (5 ms), 10 Hz actions, 20 F/T samples per action")
      .def_readwrite("physics_dt_s", &core::TimingConfig::physics_dt_s, "physics step, s")
      .def_readwrite("action_rate_hz", &core::TimingConfig::action_rate_hz, "action rate, Hz")
      .def_readwrite("ft_samples_per_action", &core::TimingConfig::ft_samples_per_action,
                     "F/T samples averaged per action tick")
      .def("ft_period_s", &core::TimingConfig::ft_period_s, "F/T sample period, s")
      .def("physics_steps_per_ft_sample", &core::TimingConfig::physics_steps_per_ft_sample,
           "Physics steps per F/T sample; ConfigError unless physics_dt_s divides the F/T period");
  py::class_<core::FormationConfig>(m, "FormationConfig", "[formation]: leader and start delay")
      .def(py::init<>(), "Leader srr, 2 s delay")
      .def_readwrite("leader", &core::FormationConfig::leader, "\"srr\" or \"srr2k\"")
      .def_readwrite("leader_delay_s", &core::FormationConfig::leader_delay_s,
                     "s the leader waits after synchronisation");
  py::class_<core::ExecutiveConfig>(m, "ExecutiveConfig", "[executive]: liveness and sessions")
      .def(py::init<>(), "The defaults")
      .def_readwrite("heartbeat_period_s", &core::ExecutiveConfig::heartbeat_period_s,
                     "s between heartbeats")
      .def_readwrite("watchdog_timeout_s", &core::ExecutiveConfig::watchdog_timeout_s,
                     "s without supervisor heartbeat before a motion stops")
      .def_readwrite("session_timeout_s", &core::ExecutiveConfig::session_timeout_s,
                     "s of owner silence before another session may claim the executive")
      .def_readwrite("key_file", &core::ExecutiveConfig::key_file,
                     "HMAC key file of commands and heartbeats (\"\": the default path)")
      .def_readwrite("auth_window_s", &core::ExecutiveConfig::auth_window_s,
                     "s: a command's or heartbeat's wall_utime must be this close to the executive's")
      .def_readwrite("open_stop", &core::ExecutiveConfig::open_stop,
                     "a STOP without the key is accepted too")
      .def_readwrite("unauthenticated_ack_rate_hz", &core::ExecutiveConfig::unauthenticated_ack_rate_hz,
                     "REASON_UNAUTHENTICATED acks per second at most; the rest are counted only")
      .def_readwrite("channel_filter", &core::ExecutiveConfig::channel_filter,
                     "the receive socket's kernel filter of the channels the executive reads");
}

void init_formation(py::module_& m) {
  py::enum_<core::MotionAxis>(m, "MotionAxis", "Motion in formation regulated by the follower")
      .value("DRIVE", core::MotionAxis::kDrive, "along x: error E_D (Eq. 5)")
      .value("CRAB", core::MotionAxis::kCrab, "along y: error E_C (Eq. 6)");
  py::enum_<core::Direction>(m, "Direction", "Direction of motion along the axis")
      .value("POSITIVE", core::Direction::kPositive, "drive forward (+x), crab left (+y)")
      .value("NEGATIVE", core::Direction::kNegative, "drive backward, crab right");
  py::enum_<core::FollowerSide>(m, "FollowerSide", "The follower's side of the leader")
      .value("LEFT", core::FollowerSide::kLeft, "+y of the leader")
      .value("RIGHT", core::FollowerSide::kRight, "-y of the leader (the paper's experiments)");
  m.def("correction_sign", &core::correction_sign, py::arg("axis"), py::arg("direction"),
        py::arg("side"), "s of V_NEW = V_B + s·(K_P·E + K_I·ΣE): +1 or -1 (Fig. 4)");

  py::class_<core::FormationReference>(m, "FormationReference", "T_Z0 and F_Y0 of Eq. 5, 6")
      .def(py::init<>(), "Zero references")
      .def(py::init([](double torque_z0_nm, double force_y0_n) {
             return core::FormationReference{torque_z0_nm, force_y0_n};
           }),
           py::arg("torque_z0_nm"), py::arg("force_y0_n"))
      .def_readwrite("torque_z0_nm", &core::FormationReference::torque_z0_nm,
                     "T_Z0: reference misalignment torque about z, N·m")
      .def_readwrite("force_y0_n", &core::FormationReference::force_y0_n,
                     "F_Y0: reference lateral force, N");
  m.def("lateral_force_torque_nm", &core::lateral_force_torque_nm, py::arg("force_y_n"),
        py::arg("lever_arm_m"), "T_FY = l·F_Y, N·m");
  m.def("drive_error_nm", &core::drive_error_nm, py::arg("wrench"), py::arg("reference"),
        py::arg("lever_arm_m"), "Eq. 5: E_D = T_Z - T_Z0 - l·F_Y, N·m");
  m.def("crab_error_n", &core::crab_error_n, py::arg("wrench"), py::arg("reference"),
        "Eq. 6: E_C = F_Y - F_Y0, N");
  m.def("reference_from", &core::reference_from, py::arg("initial"), py::arg("lever_arm_m"),
        "References that make both errors zero for this averaged wrench");
}

void init_pi(py::module_& m) {
  py::class_<core::PiGainsSi>(m, "PiGainsSi", "PiGainsConfig in SI: m/s, N·m or N")
      .def_readonly("kp_mps_per_unit", &core::PiGainsSi::kp_mps_per_unit, "K_P")
      .def_readonly("ki_mps_per_unit", &core::PiGainsSi::ki_mps_per_unit, "K_I")
      .def_readonly("integral_max", &core::PiGainsSi::integral_max, "ΣE_MAX, N·m or N")
      .def_readonly("max_step_mps", &core::PiGainsSi::max_step_mps, "ΔV_MAX per tick, m/s")
      .def_readonly("base_speed_mps", &core::PiGainsSi::base_speed_mps, "default V_B, m/s");
  m.def("to_si", &core::to_si, py::arg("gains"), "cm/s -> m/s, error unit -> N·m or N (no validation)");

  py::enum_<core::PiStatus>(m, "PiStatus", "What one PI tick did")
      .value("UPDATED", core::PiStatus::kUpdated, "Eq. 4 and 7 evaluated")
      .value("HELD_NON_FINITE", core::PiStatus::kHeldNonFinite,
             "non-finite error: last velocity held, ΣE unchanged")
      .value("NOT_IN_MOTION", core::PiStatus::kNotInMotion, "no motion begun: 0 commanded");
  py::class_<core::PiStep>(m, "PiStep", "One action tick of a PI velocity law")
      .def_readonly("status", &core::PiStep::status)
      .def_readonly("error", &core::PiStep::error, "E of this tick, N·m or N")
      .def_readonly("integral", &core::PiStep::integral, "ΣE after this tick")
      .def_readonly("unlimited_mps", &core::PiStep::unlimited_mps, "V_NEW of Eq. 4, m/s")
      .def_readonly("velocity_mps", &core::PiStep::velocity_mps, "V of Eq. 7, m/s: the command")
      .def_readonly("rate_limited", &core::PiStep::rate_limited, "Eq. 7 cut V_NEW");

  py::class_<core::PiVelocityLaw>(m, "PiVelocityLaw", "One PI velocity law, Eq. 4 and 7, per tick")
      .def(py::init<const core::PiGainsConfig&, std::string_view>(), py::arg("gains"),
           py::arg("section") = "", "Validates gains; ConfigError names section.key")
      .def("begin", &core::PiVelocityLaw::begin, py::arg("sign"), py::arg("base_speed_mps"),
           py::arg("last_velocity_mps"), "Start a motion (resets ΣE); False if invalid")
      .def("end", &core::PiVelocityLaw::end, "End the motion: later steps command 0")
      .def("step", &core::PiVelocityLaw::step, py::arg("error"), "One action tick with error E")
      .def_property_readonly("in_motion", &core::PiVelocityLaw::in_motion)
      .def_property_readonly("last_velocity_mps", &core::PiVelocityLaw::last_velocity_mps,
                             "V_LAST, m/s")
      .def_property_readonly("integral", &core::PiVelocityLaw::integral, "ΣE")
      .def_property_readonly("sign", &core::PiVelocityLaw::sign, "s of the current motion")
      .def_property_readonly("base_speed_mps", &core::PiVelocityLaw::base_speed_mps, "V_B, m/s")
      .def_property_readonly("gains", &core::PiVelocityLaw::gains, kCopy, "gains in SI");

  py::class_<core::FollowerVelocityController>(
      m, "FollowerVelocityController",
      "The follower's drive and crab laws with the formation references (§3.2.2)")
      .def(py::init<const core::ControlConfig&>(), py::arg("config"),
           "Validates config as [control]")
      .def("capture_reference", &core::FollowerVelocityController::capture_reference,
           py::arg("mean"), "T_Z0, F_Y0 from an averaged wrench; False (kept) if non-finite")
      .def("set_reference", &core::FollowerVelocityController::set_reference,
           py::arg("reference"), "Set T_Z0, F_Y0; False (kept) if non-finite")
      .def_property_readonly("reference", &core::FollowerVelocityController::reference, kCopy)
      .def_property_readonly("has_reference", &core::FollowerVelocityController::has_reference)
      .def("begin_motion", &core::FollowerVelocityController::begin_motion, py::arg("axis"),
           py::arg("direction"), py::arg("side"), py::arg("base_speed_mps"),
           py::arg("last_velocity_mps") = 0.0, "Start a drive or crab; False if invalid")
      .def("end_motion", &core::FollowerVelocityController::end_motion, "Command 0 from now on")
      .def("error", &core::FollowerVelocityController::error, py::arg("mean"),
           "Eq. 5 or 6 for the current axis")
      .def("step", &core::FollowerVelocityController::step, py::arg("mean"),
           "One action tick with this tick's averaged wrench")
      .def_property_readonly("axis", &core::FollowerVelocityController::axis)
      .def_property_readonly("sign", &core::FollowerVelocityController::sign)
      .def_property_readonly("in_motion", &core::FollowerVelocityController::in_motion)
      .def_property_readonly("lever_arm_m", &core::FollowerVelocityController::lever_arm_m);
}

void init_ft_and_safety(py::module_& m) {
  py::class_<core::FtAverager>(m, "FtAverager", "Mean wrench of each action tick's F/T samples")
      .def(py::init<int>(), py::arg("samples_per_tick"),
           "ConfigError unless in the range of timing.ft_samples_per_action")
      .def("add", &core::FtAverager::add, py::arg("sample"), "True when the sample completed a tick")
      .def_property_readonly("mean", &core::FtAverager::mean, kCopy, "Mean of the last tick")
      .def_property_readonly("pending", &core::FtAverager::pending, "Samples of the tick in progress")
      .def_property_readonly("ticks", &core::FtAverager::ticks, "Completed ticks")
      .def_property_readonly("samples_per_tick", &core::FtAverager::samples_per_tick)
      .def("reset", &core::FtAverager::reset, "Discard the tick in progress and the last mean");

  py::enum_<core::SafetyAxis>(m, "SafetyAxis", "What latched the safety stop")
      .value("NONE", core::SafetyAxis::kNone)
      .value("TORQUE_Z", core::SafetyAxis::kTorqueZ, "|T_Z| sustained over the limit")
      .value("FORCE_Y", core::SafetyAxis::kForceY, "|F_Y| sustained over the limit")
      .value("NON_FINITE", core::SafetyAxis::kNonFinite, "a NaN or Inf component")
      .value("STUCK", core::SafetyAxis::kStuck, "safety.stuck_samples identical samples")
      .value("STALE", core::SafetyAxis::kStale, "safety.stale_samples periods without a sample")
      .value("LINK_SILENT", core::SafetyAxis::kLinkSilent, "the link from the partner silent too long")
      .value("PARTNER_STOPPED", core::SafetyAxis::kPartnerStopped, "the partner stopped on a failure (told over the link)");
  py::class_<core::SafetyStop>(m, "SafetyStop", "Why the safety monitor latched")
      .def_readonly("axis", &core::SafetyStop::axis)
      .def_readonly("value", &core::SafetyStop::value, "value that latched, N·m or N (signed)")
      .def_readonly("threshold", &core::SafetyStop::threshold, "limit exceeded, N·m or N")
      .def_readonly("samples", &core::SafetyStop::samples, "consecutive over-limit samples")
      .def_readonly("component", &core::SafetyStop::component, "e.g. \"torque_nm.z\"")
      .def_readonly("sample_index", &core::SafetyStop::sample_index, "index of the latching sample")
      .def("__str__", [](const core::SafetyStop& s) { return core::describe(s); });

  py::class_<core::SafetyMonitor>(m, "SafetyMonitor", "Latching stop on sustained |T_Z| or |F_Y|")
      .def(py::init<const core::SafetyConfig&>(), py::arg("config"),
           "Validates config as [safety]")
      .def("check", &core::SafetyMonitor::check, py::arg("sample"),
           "Check one raw F/T sample; True if tripped (now or before)")
      .def("missing", &core::SafetyMonitor::missing,
           "One F/T period without a sample; True if tripped (now or before)")
      .def_property_readonly("tripped", &core::SafetyMonitor::tripped)
      .def_property_readonly("reason", &core::SafetyMonitor::reason, kCopy)
      .def_property_readonly("torque_count", &core::SafetyMonitor::torque_count)
      .def_property_readonly("force_count", &core::SafetyMonitor::force_count)
      .def("reset", &core::SafetyMonitor::reset, "Clear the latch and the counts");
}

}  // namespace

void init_core(py::module_& m) {
  py::register_exception<core::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<core::Wrench>(m, "Wrench", "Force (N) and torque (N·m) the beam exerts on a gripper")
      .def(py::init<>(), "Zero wrench")
      .def(py::init([](const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm) {
             return core::Wrench{force_n, torque_nm};
           }),
           py::arg("force_n"), py::arg("torque_nm"))
      .def_readwrite("force_n", &core::Wrench::force_n, "force, N (sensor frame)")
      .def_readwrite("torque_nm", &core::Wrench::torque_nm, "torque about the sensor origin, N·m")
      .def("all_finite", &core::Wrench::all_finite, "No NaN or Inf component");

  init_params(m);
  init_formation(m);
  init_pi(m);
  init_ft_and_safety(m);
}

}  // namespace rcc::bindings
