// rcc-executive: the real-time executive of the Robotic Construction Crew.
//
//   rcc-executive [--config FILE]... [--set key=value]... [--lcm-url URL] [--print-config]
//
// Loads and validates the configuration (the defaults are the paper's values, restated in
// config/*.toml), runs the LCM self-test, then serves commands until SIGINT or SIGTERM.
// Exit codes: 0 clean shutdown, 2 bad command line or configuration, 3 LCM unusable.
#include <csignal>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rcc/config/rcc_config.h"
#include "rcc/executive/executive_node.h"

namespace {

std::atomic<bool> g_stop{false};

void request_stop(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rcc-executive: the RCC real-time executive (F/T sampling, follower PI velocity "
               "control, safety stop) serving the supervisor over LCM"};
  std::vector<std::string> config_files;
  std::vector<std::string> overrides;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  bool print_config = false;
  bool version = false;
  app.add_option("--config", config_files,
                 "TOML file(s) applied in order over the defaults (the paper's values, as in "
                 "config/*.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "Override one value: dotted.key=value (validated like the file)");
  app.add_option("--lcm-url", lcm_url, "LCM provider URL")->capture_default_str();
  app.add_flag("--print-config", print_config, "Print the effective configuration and exit");
  app.add_flag("--version", version, "Print the version and exit");
  CLI11_PARSE(app, argc, argv);

  if (version) {
    std::printf("rcc-executive %s\n", rcc::executive::kExecutiveVersion);
    return 0;
  }
  rcc::config::RccConfig config;
  try {
    config = rcc::config::load_config(config_files, overrides);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rcc-executive: invalid configuration: %s\n", error.what());
    return 2;
  }
  if (print_config) {
    std::fputs(rcc::config::to_toml(config).c_str(), stdout);
    return 0;
  }

  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  rcc::executive::ExecutiveNode node(config, lcm_url);
  const std::string lcm_problem = node.self_test(1.0);
  if (!lcm_problem.empty()) {
    std::fprintf(stderr, "rcc-executive: %s\n", lcm_problem.c_str());
    return 3;
  }
  std::printf("rcc-executive %s: serving on %s (leader %s)\n", rcc::executive::kExecutiveVersion,
              lcm_url.c_str(), config.formation.leader.c_str());
  std::fflush(stdout);
  const int code = node.run(g_stop);
  const auto& counters = node.counters();
  std::printf("rcc-executive: stopped; commands %lld (accepted %lld, rejected %lld, malformed %lld)\n",
              static_cast<long long>(counters.commands), static_cast<long long>(counters.accepted),
              static_cast<long long>(counters.rejected), static_cast<long long>(counters.malformed));
  return code;
}
