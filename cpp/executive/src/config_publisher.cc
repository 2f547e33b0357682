// ExecutiveNode::publish_config: the effective configuration, once, on RCC_CONFIG (config_t), so
// that a log alone says which parameters produced it, signed like every executive message. Runs
// on the main thread before run().
#include "rcc/config_t.hpp"
#include "rcc/executive/executive_node.h"
#include "rcc_channels.h"
#include "signed_publish.h"

namespace rcc::executive {

void ExecutiveNode::publish_config(const std::vector<std::string>& files,
                                   const std::vector<std::string>& overrides,
                                   const std::string& listing) {
  rcc::config_t message{};
  message.utime = 0;
  message.executive_version = kExecutiveVersion;
  message.files = files;
  message.n_files = static_cast<int32_t>(files.size());
  message.overrides = overrides;
  message.n_overrides = static_cast<int32_t>(overrides.size());
  message.toml = listing;
  publish_signed(channels::kRCC_CONFIG, message, long_term_key());  // sets wall_utime
}

}  // namespace rcc::executive
