// Bindings of rcc/core (declarations only).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "rcc/core/control_config.h"
#include "rcc/core/params.h"
#include "rcc/core/wrench.h"

namespace py = pybind11;

namespace rcc::bindings {

void init_core(py::module_& m) {
  py::register_exception<core::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<core::Wrench>(m, "Wrench", "Force (N) and torque (N·m) the beam exerts on a gripper")
      .def(py::init<>())
      .def(py::init([](const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm) {
             return core::Wrench{force_n, torque_nm};
           }),
           py::arg("force_n"), py::arg("torque_nm"))
      .def_readwrite("force_n", &core::Wrench::force_n)
      .def_readwrite("torque_nm", &core::Wrench::torque_nm)
      .def("all_finite", &core::Wrench::all_finite);

  py::class_<core::PiGainsConfig>(m, "PiGainsConfig", "Gains of one PI velocity law (Eq. 4, 7)")
      .def(py::init<>())
      .def_readwrite("kp_cmps_per_unit", &core::PiGainsConfig::kp_cmps_per_unit)
      .def_readwrite("ki_cmps_per_unit", &core::PiGainsConfig::ki_cmps_per_unit)
      .def_readwrite("integral_max", &core::PiGainsConfig::integral_max)
      .def_readwrite("max_step_cmps", &core::PiGainsConfig::max_step_cmps)
      .def_readwrite("base_speed_cmps", &core::PiGainsConfig::base_speed_cmps);
  py::class_<core::ControlConfig>(m, "ControlConfig")
      .def(py::init<>())
      .def_readwrite("drive", &core::ControlConfig::drive)
      .def_readwrite("crab", &core::ControlConfig::crab)
      .def_readwrite("lateral_force_lever_arm_m", &core::ControlConfig::lateral_force_lever_arm_m);
  py::class_<core::SafetyConfig>(m, "SafetyConfig")
      .def(py::init<>())
      .def_readwrite("max_torque_z_nm", &core::SafetyConfig::max_torque_z_nm)
      .def_readwrite("max_force_y_n", &core::SafetyConfig::max_force_y_n)
      .def_readwrite("sustain_samples", &core::SafetyConfig::sustain_samples);
  py::class_<core::TimingConfig>(m, "TimingConfig")
      .def(py::init<>())
      .def_readwrite("physics_dt_s", &core::TimingConfig::physics_dt_s)
      .def_readwrite("action_rate_hz", &core::TimingConfig::action_rate_hz)
      .def_readwrite("ft_samples_per_action", &core::TimingConfig::ft_samples_per_action)
      .def("ft_period_s", &core::TimingConfig::ft_period_s)
      .def("physics_steps_per_ft_sample", &core::TimingConfig::physics_steps_per_ft_sample);
  py::class_<core::FormationConfig>(m, "FormationConfig")
      .def(py::init<>())
      .def_readwrite("leader", &core::FormationConfig::leader)
      .def_readwrite("leader_delay_s", &core::FormationConfig::leader_delay_s);
  py::class_<core::ExecutiveConfig>(m, "ExecutiveConfig")
      .def(py::init<>())
      .def_readwrite("heartbeat_period_s", &core::ExecutiveConfig::heartbeat_period_s)
      .def_readwrite("watchdog_timeout_s", &core::ExecutiveConfig::watchdog_timeout_s)
      .def_readwrite("session_timeout_s", &core::ExecutiveConfig::session_timeout_s);
}

}  // namespace rcc::bindings
