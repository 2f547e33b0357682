// LCM start-up self-test (see lcm_self_test.h).
#include "rcc/executive/lcm_self_test.h"

#include <unistd.h>

#include <chrono>

#include "rcc/heartbeat_t.hpp"

namespace rcc::executive {

std::string with_receive_buffer(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0 || url.find("recv_buf_size") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") +
         "recv_buf_size=" + std::to_string(kReceiveBufferBytes);
}

std::string lcm_self_test(lcm::LCM& lcm, const std::string& url, double timeout_s) {
  if (!lcm.good()) {
    return "LCM could not open " + url + ".\n" + kLcmRouteFix;
  }
  const std::string channel = "RCC_SELFTEST_EXECUTIVE_" + std::to_string(::getpid());
  bool received = false;
  struct Probe {
    bool* received;
    void handle(const lcm::ReceiveBuffer*, const std::string&) { *received = true; }
  } probe{&received};
  lcm::Subscription* subscription = lcm.subscribe(channel, &Probe::handle, &probe);
  rcc::heartbeat_t message{};
  message.sender = "rcc-executive self-test";
  lcm.publish(channel, &message);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(timeout_s);
  while (!received && std::chrono::steady_clock::now() < deadline) {
    lcm.handleTimeout(50);
  }
  lcm.unsubscribe(subscription);
  if (received) return "";
  return "LCM self-test failed: a message published on " + url + " did not come back within " +
         std::to_string(timeout_s) + " s.\n" + kLcmRouteFix;
}

}  // namespace rcc::executive
