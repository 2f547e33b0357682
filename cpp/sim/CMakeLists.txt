# rcc_sim: the ODE world behind core::Plant. Depends on ODE and rcc_core only (docs/design.md §2).
add_library(rcc_sim STATIC src/world.cc src/terrain.cc src/random.cc src/rover.cc src/arm.cc
            src/ft_sensor.cc src/beams.cc src/contact.cc src/collision.cc
            src/hardware_errors.cc src/ruts.cc)
target_include_directories(rcc_sim PUBLIC include PRIVATE src)
target_link_libraries(rcc_sim PUBLIC rcc_core PRIVATE PkgConfig::ODE)
# The headers every file here parses, precompiled once for the library (compile time).
target_precompile_headers(rcc_sim PRIVATE <Eigen/Core> <Eigen/Geometry> <ode/ode.h> <vector> <string>)
