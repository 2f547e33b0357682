# The top layer: where the simulated world meets the executive, and rcc-executive itself.

# rcc_sim_run_config: the whole TOML document of a simulated run (RccConfig and [world];
# rcc/apps/sim_run_config.h). Needs only rcc_sim's headers (WorldConfig is a plain struct).
add_library(rcc_sim_run_config STATIC src/sim_run_config.cc)
target_include_directories(rcc_sim_run_config PUBLIC include ${PROJECT_SOURCE_DIR}/cpp/sim/include)
target_link_libraries(rcc_sim_run_config PUBLIC rcc_config)

# rcc_simulated_plant: the ODE world as the executive's plant factory, and the executive's view
# of it (rcc/apps/simulated_plant.h). rcc_executive itself links no rcc_sim.
add_library(rcc_simulated_plant STATIC src/simulated_plant.cc)
target_include_directories(rcc_simulated_plant PUBLIC include)
target_link_libraries(rcc_simulated_plant PUBLIC rcc_executive rcc_sim)

# rcc-executive, installed onto the environment's PATH (the venv's bin/).
#
# RUNPATH: relative to the installed binary ($ORIGIN), never to the build environment (pip's
# isolated build env is deleted after the build). liblcm comes from the `lcm` wheel, which puts it
# in <site-packages>/lib; scripts land in <prefix>/bin and site-packages in
# <prefix>/lib/pythonX.Y/site-packages (a venv, --user or --prefix install), or
# <prefix>/lib/python3/dist-packages (Debian's system Python).
add_executable(rcc-executive src/rcc_executive_main.cc)
target_link_libraries(rcc-executive PRIVATE rcc_sim_run_config rcc_simulated_plant rcc_executive
  CLI11::CLI11)
# The command line and start-up only (the loop is in the libraries, at the build's flags): -O1
# compiles CLI11's headers in two thirds of -O3's time.
target_compile_options(rcc-executive PRIVATE -O1)
set(_pyver python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR})
set_target_properties(rcc-executive PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  BUILD_RPATH ${RCC_LCM_LIBDIR}
  INSTALL_RPATH "$ORIGIN/../lib/${_pyver}/site-packages/lib;$ORIGIN/../lib/python3/dist-packages/lib")
target_link_options(rcc-executive PRIVATE "LINKER:--enable-new-dtags")
if(NOT DEFINED SKBUILD_SCRIPTS_DIR)
  set(SKBUILD_SCRIPTS_DIR bin)
endif()
install(TARGETS rcc-executive RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
