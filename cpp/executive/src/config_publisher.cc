// ExecutiveNode::publish_config: the effective configuration, once, on RCC_CONFIG (config_t), so
// that a log alone says which parameters produced it. Runs on the main thread before run().
#include <chrono>

#include "rcc/config_t.hpp"
#include "rcc/executive/executive_node.h"
#include "rcc_channels.h"

namespace rcc::executive {

void ExecutiveNode::publish_config(const std::vector<std::string>& files,
                                   const std::vector<std::string>& overrides,
                                   const std::string& listing) {
  rcc::config_t message{};
  message.utime = 0;
  message.wall_utime = std::chrono::duration_cast<std::chrono::microseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  message.executive_version = kExecutiveVersion;
  message.files = files;
  message.n_files = static_cast<int32_t>(files.size());
  message.overrides = overrides;
  message.n_overrides = static_cast<int32_t>(overrides.size());
  message.toml = listing;
  lcm_.publish(channels::kRCC_CONFIG, &message);
}

}  // namespace rcc::executive
