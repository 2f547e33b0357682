# rcc_message_auth: the mac both sides put on a message and the key file (message_auth.h, OpenSSL);
# the executive and the supervisor's receive gate (cpp/gate) link it.
add_library(rcc_message_auth STATIC src/message_auth.cc)
target_include_directories(rcc_message_auth PUBLIC include)
target_link_libraries(rcc_message_auth PRIVATE OpenSSL::Crypto)

# rcc_executive: command admission, the rovers' stacks, the fixed-rate loop, LCM I/O.
# It drives the plant through core::Plant, built by the plant factory it is handed (cpp/apps: the
# simulated world). It links no rcc_sim.
add_library(rcc_executive STATIC
  src/command_verdict.cc
  src/command_rules.cc
  src/command_kinds.cc
  src/command_check.cc
  src/session_keys.cc
  src/seq_gaps.cc
  src/safety_limits.cc
  src/lcm_self_test.cc
  src/inter_rover_link.cc
  src/pacer.cc
  src/lockstep.cc
  src/io_wakeup.cc
  src/rover_stack.cc
  src/team.cc
  src/wrench_statistics.cc
  src/ft_sampling.cc
  src/action_tick.cc
  src/motion_end.cc
  src/control_loop.cc
  src/observation_service.cc
  src/png_encode.cc
  src/lcm_messages.cc
  src/executive_node.cc
  src/executive_admission.cc
  src/session_admission.cc
  src/control_jobs.cc
  src/executive_publish.cc
  src/config_publisher.cc
)
target_include_directories(rcc_executive PUBLIC include)
target_link_libraries(rcc_executive PUBLIC rcc_core rcc_config rcc_vision rcc_message_auth rcc_lcmtypes_cpp lcm
  Threads::Threads PRIVATE rcc_udpm PNG::PNG OpenSSL::Crypto)
target_compile_definitions(rcc_executive PUBLIC RCC_VERSION="${PROJECT_VERSION}")
# lcm-gen's C++ decoders compute `length - 1` on a string length read from the message: with
# INT32_MIN that is signed overflow (undefined; found by tests/fuzz). -fwrapv defines it (it wraps,
# the decoder then throws std::length_error, which safe_decode.h turns into "does not decode").
target_compile_options(rcc_executive PRIVATE -fwrapv)
# The headers every file here parses, precompiled once for the library (compile time).
target_precompile_headers(rcc_executive PRIVATE <Eigen/Core> <Eigen/Geometry> <string> <vector> <array> <atomic> <lcm/lcm-cpp.hpp>)
