// rcc_supervisor._core: the compiled core of RCC, for tests, tools and benchmarks. The supervisor
// itself talks to the executive over LCM only.
#include "bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "RCC compiled core: control laws, config, simulated world and vision";
  m.attr("__version__") = RCC_VERSION;
  rcc::bindings::init_core(m);
  rcc::bindings::init_config(m);
  rcc::bindings::init_sim(m);
  rcc::bindings::init_vision(m);
}
