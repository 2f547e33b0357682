// rcc_supervisor._core: the compiled core of RCC, for tests, tools and benchmarks, and the
// supervisor's LCM receive path (gate_py.cc), which checks what the executive sends.
#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "RCC compiled core: control laws, config, simulated world, vision, LCM receive gate";
  m.attr("__version__") = RCC_VERSION;
  rcc::bindings::init_core(m);
  rcc::bindings::init_config(m);
  rcc::bindings::init_sim(m);
  rcc::bindings::init_vision(m);
  rcc::bindings::init_gate(m);
}
