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

/// The kernel receive buffer the executive asks for (LCM's udpm `recv_buf_size`): its socket also
/// receives every message it publishes itself (multicast loopback), and a --fast burst of
/// telemetry must not push a command out. The kernel caps it at net.core.rmem_max, which
/// tools/lcm-multicast-route.sh raises to 8 MB.
inline constexpr int kReceiveBufferBytes = 8 * 1024 * 1024;

/// `url` with recv_buf_size=kReceiveBufferBytes added (udpm URLs that do not set one).
std::string with_receive_buffer(const std::string& url);

/// Returns "" when a message published on `lcm` came back within `timeout_s`, otherwise a
/// description of the failure (with kLcmRouteFix).
std::string lcm_self_test(lcm::LCM& lcm, const std::string& url, double timeout_s);

}  // namespace rcc::executive
