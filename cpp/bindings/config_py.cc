// Bindings of the configuration: load and validate a simulated run's whole document
// (rcc/apps/sim_run_config.h: RccConfig and [world]) exactly as the executive does. Python calls
// it RccConfig.
#include <pybind11/stl.h>

#include "bindings.h"
#include "rcc/apps/sim_run_config.h"

namespace py = pybind11;

namespace rcc::bindings {

void init_config(py::module_& m) {
  using apps::SimRunConfig;
  py::class_<SimRunConfig>(m, "RccConfig", "The validated RCC configuration (config/*.toml)")
      .def(py::init<>(), "The defaults: the paper's values")
      .def_readwrite("control", &config::RccConfig::control)
      .def_readwrite("safety", &config::RccConfig::safety)
      .def_readwrite("timing", &config::RccConfig::timing)
      .def_readwrite("link", &config::RccConfig::link)
      .def_readwrite("formation", &config::RccConfig::formation)
      .def_readwrite("executive", &config::RccConfig::executive)
      .def("validate", &SimRunConfig::validate, "Raise ConfigError on any invalid field")
      .def("to_toml", [](const SimRunConfig& c) { return apps::to_toml(c); },
           "Every field as dotted.key = value lines");

  m.def("load_config", &apps::load_config, py::arg("paths") = std::vector<std::string>(),
        py::arg("overrides") = std::vector<std::string>(),
        "Defaults, then each TOML file in paths, then key=value overrides; validated");
  m.def("apply_toml", &apps::apply_toml, py::arg("config"), py::arg("toml_text"),
        py::arg("source"), "Apply a TOML document on top of config (unchanged on error)");
  m.def("apply_override", &apps::apply_override, py::arg("config"), py::arg("assignment"),
        "Apply one dotted.key=value override");
}

}  // namespace rcc::bindings
