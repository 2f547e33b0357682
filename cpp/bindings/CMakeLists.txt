# rcc_supervisor._core: thin pybind11 bindings of core, config (a simulated run's whole document,
# cpp/apps), sim and vision (declarations only).
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core MODULE module.cc core_py.cc config_py.cc sim_py.cc vision_py.cc)
target_link_libraries(_core PRIVATE rcc_core rcc_config rcc_sim_run_config rcc_sim rcc_vision)
target_compile_definitions(_core PRIVATE RCC_VERSION="${PROJECT_VERSION}")
# pybind11's headers parsed once for the five files.
target_precompile_headers(_core PRIVATE <pybind11/pybind11.h> <pybind11/stl.h> <pybind11/eigen.h>)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RCC_PYTHONPATH}/rcc_supervisor)
install(TARGETS _core LIBRARY DESTINATION rcc_supervisor)
