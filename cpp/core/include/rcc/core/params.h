// Parameters: one declaration per field gives its TOML key, type, unit and accepted range.
//
// Every config struct has a member template
//     template <class V> void visit(V& v) {
//       v.real("kp_cmps_per_lbfin", kp_cmps_per_lbfin, {0.0, 100.0}, "(cm/s)/(lbf·in)");
//       v.integer("sustain_samples", sustain_samples, {1, 1000});
//       v.flag("enabled", enabled);
//       v.text("leader", leader, {"srr", "srr2k"});   // one of the allowed words
//       v.section("drive", drive);        // a nested struct: [parent.drive]
//     }
// and the same declaration serves every purpose: range validation (FieldValidator, here),
// reading TOML (rcc/config/toml_reader.h), listing and comparing fields (tests, bindings).
// Ranges are closed intervals; every real must also be finite.
//
// Not RT safe (allocates strings); used at start-up only.
#pragma once

#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rcc::core {

/// Thrown for an invalid configuration value; the message names the key, the value and the
/// accepted range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct RealRange {
  double min = -kInf;
  double max = kInf;
};

struct IntRange {
  long long min = std::numeric_limits<long long>::min();
  long long max = std::numeric_limits<long long>::max();
};

/// "[0, 100]", "[0.001, inf)" — the accepted range as printed in error messages.
std::string describe(RealRange range);
std::string describe(IntRange range);

/// Formats a double the way error messages print values ("nan", "-inf", "0.4").
std::string format_value(double value);

/// Joins a section path and a key: ("control.drive", "kp") -> "control.drive.kp".
std::string join_key(std::string_view prefix, std::string_view key);

/// Checks every field of a struct against its declared range; throws ConfigError at the first
/// violation. Use through validate_fields().
class FieldValidator {
 public:
  explicit FieldValidator(std::string prefix) : prefix_(std::move(prefix)) {}

  void real(std::string_view key, double& value, RealRange range, std::string_view unit = "");
  void integer(std::string_view key, int& value, IntRange range);
  void flag(std::string_view, bool&) {}
  void text(std::string_view key, std::string& value,
            std::initializer_list<std::string_view> allowed);

  template <class Section>
  void section(std::string_view key, Section& sub) {
    FieldValidator inner(join_key(prefix_, key));
    sub.visit(inner);
  }

 private:
  std::string prefix_;
};

/// Validates every declared field of `params` (a struct with visit()); `prefix` is its TOML
/// section, used in messages.
template <class Params>
void validate_fields(const Params& params, std::string_view prefix) {
  Params copy = params;  // visit() takes a mutable struct; validation must not change it
  FieldValidator validator{std::string(prefix)};
  copy.visit(validator);
}

}  // namespace rcc::core
