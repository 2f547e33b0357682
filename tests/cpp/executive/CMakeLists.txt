rcc_add_gtest(command_check_test SOURCES command_check_test.cc command_kinds_test.cc LIBS rcc_executive)
rcc_add_gtest(inter_rover_link_test SOURCES inter_rover_link_test.cc LIBS rcc_executive)
rcc_add_gtest(rover_stack_test SOURCES rover_stack_test.cc LIBS rcc_executive rcc_simulated_plant)
rcc_add_gtest(lockstep_test SOURCES lockstep_test.cc LIBS rcc_executive)
rcc_add_gtest(message_auth_test SOURCES message_auth_test.cc LIBS rcc_executive)
rcc_add_gtest(io_wakeup_test SOURCES io_wakeup_test.cc LIBS rcc_executive)
rcc_add_gtest(png_encode_test SOURCES png_encode_test.cc LIBS rcc_executive PNG::PNG)
# The steps of ControlLoop::run, each on its own (fake_plant.h scripts the plant).
rcc_add_gtest(motion_steps_test
  SOURCES wrench_statistics_test.cc motion_end_test.cc ft_sampling_test.cc action_tick_test.cc
  LIBS rcc_executive)
rcc_add_gtest(session_keys_test SOURCES session_keys_test.cc LIBS rcc_executive)
