# rcc_executive: command admission, LCM I/O, the fixed-rate loop. The only library that links LCM.
add_library(rcc_executive STATIC
  src/command_check.cc
  src/lcm_self_test.cc
  src/executive_node.cc
)
target_include_directories(rcc_executive PUBLIC include)
target_link_libraries(rcc_executive PUBLIC rcc_core rcc_config rcc_lcmtypes_cpp lcm)
