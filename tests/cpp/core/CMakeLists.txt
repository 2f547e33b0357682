# The core control library, tested alone (it links nothing but Eigen).
rcc_add_gtest(rcc_core_test
  SOURCES
    correction_sign_test.cc
    formation_error_test.cc
    pi_velocity_test.cc
    follower_velocity_test.cc
    formation_steering_test.cc
    formation_settle_test.cc
    leader_pace_test.cc
    crab_heading_hold_test.cc
    formation_steering_loop_test.cc
    ft_averager_test.cc
    safety_monitor_test.cc
    fault_schedule_test.cc
  LIBS rcc_core)
