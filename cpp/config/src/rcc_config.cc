// Loading and validating RccConfig (see rcc_config.h).
#include "rcc/config/rcc_config.h"

#include <cstdio>
#include <fstream>
#include <cctype>
#include <cmath>
#include <cstring>
#include <sstream>

#include "rcc/config/toml_reader.h"

namespace rcc::config {
namespace {

/// A TOML basic string's content: quote, backslash and control characters escaped, so that a
/// value holding them (a key_file path with a quote) reads back as itself.
std::string toml_escaped(const std::string& value) {
  std::string out;
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04X", u);
      out += code;
    } else {
      out += c;
    }
  }
  return out;
}


/// Writes "key = value" lines through the same visit() declarations.
class TomlWriter {
 public:
  TomlWriter(std::ostringstream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void real(std::string_view key, double& value, core::RealRange, std::string_view = "") {
    out_ << core::join_key(prefix_, key) << " = " << core::format_value(value) << "\n";
  }
  void integer(std::string_view key, int& value, core::IntRange) {
    out_ << core::join_key(prefix_, key) << " = " << value << "\n";
  }
  void flag(std::string_view key, bool& value) {
    out_ << core::join_key(prefix_, key) << " = " << (value ? "true" : "false") << "\n";
  }
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view>) {
    out_ << core::join_key(prefix_, key) << " = \"" << toml_escaped(value) << "\"\n";
  }
  template <class Section>
  void section(std::string_view key, Section& sub) {
    TomlWriter inner(out_, core::join_key(prefix_, key));
    sub.visit(inner);
  }

 private:
  std::ostringstream& out_;
  std::string prefix_;
};

}  // namespace

void RccConfig::validate() const {
  core::validate_fields(*this, "");
  timing.physics_steps_per_ft_sample();
  // Eq. 5's lever arm is the wrist's sensor-to-grasp distance: one physical length, two users.
  if (std::abs(control.lateral_force_lever_arm_m - world.wrist.sensor_to_grasp_m) > 1e-3) {
    throw core::ConfigError(
        "control.lateral_force_lever_arm_m = " + core::format_value(control.lateral_force_lever_arm_m) +
        " does not match world.wrist.sensor_to_grasp_m = " +
        core::format_value(world.wrist.sensor_to_grasp_m) +
        "; accepted: equal within 0.001 m (the lever arm of T_FY is the sensor-to-grasp distance)");
  }
  // --fast: the world may run `lead` ahead of the supervisor's acknowledged time, and the
  // sim-time watchdog fires `watchdog` after it; a lead beyond the watchdog would stop every
  // motion before the supervisor could answer (executive/lockstep.h).
  if (executive.lockstep_lead_s > executive.watchdog_timeout_s) {
    throw core::ConfigError("executive.lockstep_lead_s = " + core::format_value(executive.lockstep_lead_s) +
                            " exceeds executive.watchdog_timeout_s = " +
                            core::format_value(executive.watchdog_timeout_s) +
                            "; accepted: lockstep_lead_s <= watchdog_timeout_s");
  }
  // The follower holds an action sent at most one tick plus the latency ago: a silence timeout
  // below that would stop every follower in every motion.
  const double period_s = 1.0 / timing.action_rate_hz;
  if (link.silence_timeout_s <= link.latency_s + period_s) {
    throw core::ConfigError("link.silence_timeout_s = " + core::format_value(link.silence_timeout_s) +
                            " s is not above link.latency_s + one action period = " +
                            core::format_value(link.latency_s + period_s) +
                            " s; accepted: larger (the follower would stop in every motion)");
  }
  // Each rover's silence check compares its partner's send time with its own clock: the clock
  // offset adds to the apparent silence in one direction (the follower's check when its clock is
  // ahead, the leader's when it is behind), so it must leave the timeout room for a tick and the
  // latency.
  if (std::abs(link.clock_offset_s) + link.latency_s + period_s >= link.silence_timeout_s) {
    throw core::ConfigError("link.clock_offset_s = " + core::format_value(link.clock_offset_s) +
                            " s: |offset| + link.latency_s + one action period = " +
                            core::format_value(std::abs(link.clock_offset_s) + link.latency_s + period_s) +
                            " s reaches link.silence_timeout_s = " + core::format_value(link.silence_timeout_s) +
                            " s; accepted: below it (a rover would stop on a silence that is only its clock)");
  }
}

/// toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour) when it tests a code point in
/// U+00A1..U+0499, U+2D4E..U+3147 or U+FB06..U+FEFE for non-ASCII whitespace, which it does for
/// such a character outside a comment, in strings too (found by tests/fuzz/fuzz_toml_config).
/// Our files need non-ASCII text only in comments: anywhere else it is refused here.
static void refuse_bare_non_ascii(const std::string& text, const std::string& source) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } in = In::kCode;
  int line = 1;
  int column = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    auto at = [&](const char* word) { return text.compare(i, std::strlen(word), word) == 0; };
    if (in != In::kComment && static_cast<unsigned char>(c) >= 0x80) {
      throw core::ConfigError(source + ": not accepted: a non-ASCII character outside a comment "
                              "(line " + std::to_string(line) + ", column " +
                              std::to_string(column) + "); accepted: ASCII keys, values and strings");
    }
    switch (in) {
      case In::kCode:
        if (c == '#') in = In::kComment;
        else if (at("\"\"\"")) { in = In::kMultiBasic; i += 2; }
        else if (at("'''")) { in = In::kMultiLiteral; i += 2; }
        else if (c == '"') in = In::kBasic;
        else if (c == '\'') in = In::kLiteral;
        break;
      case In::kComment:
        if (c == '\n') in = In::kCode;
        break;
      case In::kBasic:
        if (c == '\\') ++i;
        else if (c == '"' || c == '\n') in = In::kCode;
        break;
      case In::kLiteral:
        if (c == '\'' || c == '\n') in = In::kCode;
        break;
      case In::kMultiBasic:
        if (c == '\\') ++i;
        else if (at("\"\"\"")) { in = In::kCode; i += 2; }
        break;
      case In::kMultiLiteral:
        if (at("'''")) { in = In::kCode; i += 2; }
        break;
    }
    if (c == '\n') {
      ++line;
      column = 0;
    }
  }
}

void apply_toml(RccConfig& config, const std::string& toml_text, const std::string& source) {
  refuse_bare_non_ascii(toml_text, source);
  toml::table table;
  try {
    table = toml::parse(toml_text, source);
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << source << ": not valid TOML: " << error.description() << " (line "
            << error.source().begin.line << ", column " << error.source().begin.column << ")";
    throw core::ConfigError(message.str());
  }
  RccConfig updated = config;
  TomlReader reader(table, "");
  updated.visit(reader);
  reader.reject_unknown_keys();
  config = updated;
}

void apply_override(RccConfig& config, const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw core::ConfigError("--set " + assignment + ": expected dotted.key=value");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  try {
    apply_toml(config, key + " = " + value, "--set " + key);
  } catch (const core::ConfigError&) {
    // A bare word is meant as a string (--set formation.leader=srr2k).
    if (value.empty() || value.front() == '"') throw;
    bool bare_word = std::isalpha(static_cast<unsigned char>(value.front())) != 0;
    for (char c : value) {
      bare_word = bare_word && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
    }
    if (!bare_word || value == "true" || value == "false" || value == "nan" || value == "inf") throw;
    apply_toml(config, key + " = \"" + value + "\"", "--set " + key);
  }
}

RccConfig load_config(const std::vector<std::string>& paths,
                      const std::vector<std::string>& overrides) {
  RccConfig config;
  for (const std::string& path : paths) {
    std::ifstream file(path);
    if (!file) throw core::ConfigError("cannot read config file " + path);
    std::ostringstream text;
    text << file.rdbuf();
    apply_toml(config, text.str(), path);
  }
  for (const std::string& assignment : overrides) apply_override(config, assignment);
  config.validate();
  return config;
}

std::string to_toml(const RccConfig& config) {
  std::ostringstream out;
  RccConfig copy = config;
  TomlWriter writer(out, "");
  copy.visit(writer);
  return out.str();
}

}  // namespace rcc::config
