# rcc_core: pure control logic. Depends on the standard library and Eigen only — never on ODE,
# OpenCV, LCM or pybind11 (docs/design.md §2).
add_library(rcc_core STATIC
  src/params.cc
  src/control_config.cc
  src/pi_velocity.cc
  src/follower_velocity.cc
  src/formation_steering.cc
  src/formation_settle.cc
  src/ft_averager.cc
  src/safety_monitor.cc
  src/fault_schedule.cc
)
target_include_directories(rcc_core PUBLIC include)
target_link_libraries(rcc_core PUBLIC Eigen3::Eigen)
