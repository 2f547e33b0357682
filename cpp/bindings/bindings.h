// One init function per wrapped library; module.cc calls them in dependency order.
#pragma once

#include <pybind11/pybind11.h>

namespace rcc::bindings {

void init_core(pybind11::module_& m);     // core_py.cc: PI, averager, safety, params
void init_config(pybind11::module_& m);   // config_py.cc: RccConfig loading and validation
void init_sim(pybind11::module_& m);      // sim_py.cc: the ODE world
void init_vision(pybind11::module_& m);   // vision_py.cc: rendering and fiducial detection
void init_gate(pybind11::module_& m);     // gate_py.cc: the supervisor's checked LCM receive path

}  // namespace rcc::bindings
