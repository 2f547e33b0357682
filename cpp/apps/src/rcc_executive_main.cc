// rcc-executive: the real-time executive of the Robotic Construction Crew.
//
//   rcc-executive [--config FILE]... [--set key=value]... [--lcm-url URL]
//                 [--fast | --realtime [FACTOR]] [--key-file FILE | --insecure-no-auth]
//                 [--exit-with-stdin] [--print-config] [--print-schema] [--version]
//
// Loads and validates the configuration: a simulated run's whole document
// (rcc/apps/sim_run_config.h: RCC's configuration and [world]; the defaults are the paper's
// values, restated in config/*.toml). Builds the simulated world and hands it to the executive as
// its plant factory (rcc/apps/simulated_plant.h) with the software's part of the configuration,
// runs the LCM self-test, then serves commands until SIGINT or SIGTERM. The effective
// configuration (the document's listing) is published once on RCC_CONFIG after the self-test.
// --print-schema prints the document's JSON Schema (rcc/config/schema.h). --fast (default)
// steps as fast as possible while a motion runs and freezes the world between commands;
// --realtime FACTOR paces the loop at FACTOR × real time.
// Commands and supervisor heartbeats are authenticated (HMAC-SHA256, executive/message_auth.h)
// with the key of --key-file, else executive.key_file, else the default path; running without a
// key needs --insecure-no-auth and prints a warning.
// Exit codes: 0 clean shutdown, 2 bad command line, configuration or key file, 3 LCM unusable,
// 4 the world could not be built.
#include <atomic>
#include <csignal>
#include <unistd.h>
#include <thread>
#include <memory>
#include <optional>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rcc/apps/sim_run_config.h"
#include "rcc/apps/simulated_plant.h"
#include "rcc/executive/executive_node.h"
#include "rcc/executive/safety_limits.h"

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
  bool print_schema = false;
  bool version = false;
  bool fast = false;
  double realtime_factor = 0.0;
  app.add_option("--config", config_files,
                 "TOML file(s) applied in order over the defaults (the paper's values, as in "
                 "config/*.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "Override one value: dotted.key=value (validated like the file)");
  app.add_option("--lcm-url", lcm_url, "LCM provider URL")->capture_default_str();
  auto* fast_flag = app.add_flag("--fast", fast,
                                 "Step as fast as possible while a motion runs (default)");
  app.add_option("--realtime", realtime_factor,
                 "Pace the loop against the wall clock at FACTOR x real time (default 1)")
      ->expected(0, 1)
      ->default_str("1")
      ->check(CLI::Range(0.01, 1000.0))
      ->excludes(fast_flag);
  bool exit_with_stdin = false;
  app.add_flag("--exit-with-stdin", exit_with_stdin,
               "Stop (as on SIGTERM: motion stopped first) when standard input reaches end of file: "
               "a parent that starts the executive with a pipe on stdin takes it down when it dies, "
               "however it dies");
  std::string key_file;
  bool insecure_no_auth = false;
  auto* key_option = app.add_option("--key-file", key_file,
                                    "HMAC-SHA256 key file of commands and heartbeats (mode 0600, "
                                    "`rcc keygen`); default: executive.key_file, else $RCC_KEY_FILE, "
                                    "else ~/.config/rcc/rcc.key");
  app.add_flag("--insecure-no-auth", insecure_no_auth,
               "Run without a key: commands and heartbeats are NOT authenticated (anyone on the "
               "LCM group can command the rovers); prints a warning")
      ->excludes(key_option);
  bool allow_unsafe_limits = false;
  app.add_flag("--allow-unsafe-limits", allow_unsafe_limits,
               "Accept safety limits above the reference values (wrench thresholds of the paper, "
               "sustain window, watchdog, liveness); each is printed as a warning");
  app.add_flag("--print-config", print_config, "Print the effective configuration and exit");
  app.add_flag("--print-schema", print_schema,
               "Print the JSON Schema of the configuration (key, type, unit, range, default) and exit");
  app.add_flag("--version", version, "Print the version and exit");
  CLI11_PARSE(app, argc, argv);
  if (app.count("--realtime") > 0 && realtime_factor <= 0.0) realtime_factor = 1.0;

  if (version) {
    std::printf("rcc-executive %s\n", rcc::executive::kExecutiveVersion);
    return 0;
  }
  if (print_schema) {
    std::fputs(rcc::apps::json_schema().c_str(), stdout);
    return 0;
  }
  rcc::apps::SimRunConfig config;
  try {
    config = rcc::apps::load_config(config_files, overrides);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rcc-executive: invalid configuration: %s\n", error.what());
    return 2;
  }
  if (print_config) {
    std::fputs(rcc::apps::to_toml(config).c_str(), stdout);
    return 0;
  }

  const std::vector<std::string> unsafe = rcc::executive::unsafe_limits(config);
  for (const std::string& limit : unsafe) {
    std::fprintf(stderr, "rcc-executive: %s: %s\n",
                 allow_unsafe_limits ? "WARNING: unsafe limit allowed" : "unsafe limit", limit.c_str());
  }
  if (!unsafe.empty() && !allow_unsafe_limits) {
    std::fprintf(stderr, "rcc-executive: refusing %zu safety limit(s) above the reference values; "
                         "lower them or pass --allow-unsafe-limits\n", unsafe.size());
    return 2;
  }

  std::optional<rcc::executive::MacKey> key;
  if (insecure_no_auth) {
    std::fprintf(stderr,
                 "rcc-executive: WARNING: --insecure-no-auth: commands and heartbeats are NOT "
                 "authenticated; anyone on the LCM group can command and stop the rovers\n");
  } else {
    const std::string path = !key_file.empty()                   ? key_file
                             : !config.executive.key_file.empty() ? config.executive.key_file
                                                                   : rcc::executive::default_key_path();
    try {
      key = rcc::executive::load_key(path);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "rcc-executive: %s (or run with --insecure-no-auth)\n", error.what());
      return 2;
    }
  }

  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);

  std::unique_ptr<rcc::executive::ExecutiveNode> node;
  try {
    node = std::make_unique<rcc::executive::ExecutiveNode>(
        config, rcc::apps::simulated_plant(config.world, config.timing.physics_dt_s),
        rcc::executive::NodeOptions{lcm_url, realtime_factor, key});
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rcc-executive: could not build the world: %s\n", error.what());
    return 4;
  }
  const std::string lcm_problem = node->self_test(1.0);
  if (!lcm_problem.empty()) {
    std::fprintf(stderr, "rcc-executive: %s\n", lcm_problem.c_str());
    return 3;
  }
  node->publish_config(config_files, overrides, rcc::apps::to_toml(config));
  std::printf("rcc-executive %s: serving on %s (%s, leader %s, seed %d)\n",
              rcc::executive::kExecutiveVersion, lcm_url.c_str(),
              realtime_factor > 0.0 ? ("realtime x" + std::to_string(realtime_factor)).c_str() : "fast",
              config.formation.leader.c_str(), config.world.seed);
  std::fflush(stdout);
  if (exit_with_stdin) {
    // Blocks in read(2) until the parent's end of the pipe closes (its exit, even by SIGKILL).
    std::thread([] {
      char buffer[256];
      while (::read(STDIN_FILENO, buffer, sizeof buffer) > 0) {
      }
      g_stop = true;
    }).detach();
  }
  const int code = node->run(g_stop);
  const auto& counters = node->counters();
  std::printf("rcc-executive: stopped; commands %lld (accepted %lld, rejected %lld, malformed %lld); "
              "not authentic %lld (the long-term key in a keyed session %lld), replays %lld\n",
              static_cast<long long>(counters.commands.load()),
              static_cast<long long>(counters.accepted.load()),
              static_cast<long long>(counters.rejected.load()),
              static_cast<long long>(counters.malformed.load()),
              static_cast<long long>(counters.auth_rejected.load()),
              static_cast<long long>(counters.long_term_key_rejected.load()),
              static_cast<long long>(counters.replay_rejected.load()));
  return code;
}
