# rcc_gate: the supervisor's LCM receive path (lcm_gate.h) and the checks it runs on every message
# before Python sees it (packet_gate.h: no LCM, unit-tested in tests/cpp/gate). Linked into the
# Python module (cpp/bindings); the mac is the executive's own (rcc_message_auth).
add_library(rcc_gate STATIC src/packet_gate.cc src/lcm_gate.cc)
target_include_directories(rcc_gate PUBLIC include)
target_link_libraries(rcc_gate PUBLIC rcc_message_auth lcm Threads::Threads)
