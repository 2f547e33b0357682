# rcc_supervisor._core: thin pybind11 bindings of core, config (a simulated run's whole document,
# cpp/apps), sim and vision (declarations only), and the supervisor's LCM receive gate (cpp/gate).
find_package(pybind11 CONFIG REQUIRED)
# No link-time optimisation of the glue (pybind11 adds -flto unless this is defined): its link
# would recompile the six files again.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)

pybind11_add_module(_core MODULE module.cc core_py.cc config_py.cc sim_py.cc vision_py.cc gate_py.cc)
target_link_libraries(_core PRIVATE rcc_core rcc_config rcc_sim_run_config rcc_sim rcc_vision rcc_gate)
# liblcm.so of the lcm wheel: site-packages/lib, beside rcc_supervisor/ once installed.
set_target_properties(_core PROPERTIES BUILD_RPATH ${RCC_LCM_LIBDIR} INSTALL_RPATH "$ORIGIN/../lib")
target_link_options(_core PRIVATE "LINKER:--enable-new-dtags")
target_compile_definitions(_core PRIVATE RCC_VERSION="${PROJECT_VERSION}")
# Declarations only: the glue needs no -O3 (the libraries it binds keep the build's flags), and
# pybind11's headers are parsed once for the six files. Both halve the module's compile time.
target_compile_options(_core PRIVATE -O1)
target_precompile_headers(_core PRIVATE <pybind11/pybind11.h> <pybind11/stl.h> <pybind11/eigen.h>)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${RCC_PYTHONPATH}/rcc_supervisor)
install(TARGETS _core LIBRARY DESTINATION rcc_supervisor)
