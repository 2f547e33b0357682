# The ODE world, one file per concept (world_test_support.h: what they share).
rcc_add_gtest(rcc_sim_test
  SOURCES
    world_config_test.cc
    world_motion_test.cc
    world_grasp_test.cc
    world_determinism_test.cc
    world_solver_test.cc
    world_terrain_test.cc
    world_ruts_test.cc
    hardware_errors_test.cc
  LIBS rcc_sim)
# The sensor model is internal to rcc_sim: its test reads the private header.
rcc_add_gtest(rcc_ft_sensor_test SOURCES ft_sensor_test.cc LIBS rcc_sim)
target_include_directories(rcc_ft_sensor_test PRIVATE ${PROJECT_SOURCE_DIR}/cpp/sim/src)
# The wheel's ground envelope is internal to rcc_sim too: its test reads the private header.
rcc_add_gtest(rcc_wheel_envelope_test SOURCES wheel_envelope_test.cc LIBS rcc_sim)
target_include_directories(rcc_wheel_envelope_test PRIVATE ${PROJECT_SOURCE_DIR}/cpp/sim/src)
# The ruts' law is internal to rcc_sim as well.
rcc_add_gtest(rcc_ruts_test SOURCES ruts_test.cc LIBS rcc_sim)
target_include_directories(rcc_ruts_test PRIVATE ${PROJECT_SOURCE_DIR}/cpp/sim/src)
