// LCM start-up self-test: publish one message and receive it back on the same URL.
//
// udpm needs the loopback interface to carry multicast; without that route a message either
// never comes back or leaves through the default interface. On failure the message names the URL
// and gives the exact fix (as root): ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo
#pragma once

#include <string>

#include <lcm/lcm-cpp.hpp>

namespace rcc::executive {

/// The fix printed by every program when LCM cannot loop a message back.
inline constexpr const char* kLcmRouteFix =
    "LCM udpm needs a loopback multicast route; as root run:\n"
    "  ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo\n"
    "(`make run` and `make test` do this themselves, as root).";

/// Returns "" when a message published on `lcm` came back within `timeout_s`, otherwise a
/// description of the failure (with kLcmRouteFix).
std::string lcm_self_test(lcm::LCM& lcm, const std::string& url, double timeout_s);

}  // namespace rcc::executive
