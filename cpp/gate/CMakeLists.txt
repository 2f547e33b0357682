# rcc_gate: the supervisor's LCM receive path (lcm_gate.h; on udpm its own socket, udpm_receiver.h)
# and the checks it runs on every message before Python sees it (packet_gate.h: no LCM). Linked
# into the Python module (cpp/bindings), unit-tested in tests/cpp/gate; the mac is the
# executive's own (rcc_message_auth).
# rcc_udpm: LCM's UDP multicast wire protocol received many packets per system call
# (udpm_receiver.h: no LCM library, sockets only), with a kernel filter of the channels read
# (channel_filter.h); the gate and the executive read through it.
add_library(rcc_udpm STATIC src/udpm_receiver.cc src/channel_filter.cc)
target_include_directories(rcc_udpm PUBLIC include)

add_library(rcc_gate STATIC src/packet_gate.cc src/lcm_gate.cc)
target_include_directories(rcc_gate PUBLIC include)
target_link_libraries(rcc_gate PUBLIC rcc_udpm rcc_message_auth lcm Threads::Threads)
