// Range validation of declared parameters (see params.h).
#include "rcc/core/params.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace rcc::core {

std::string format_value(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest text that reads back to exactly this double (0.4 prints as "0.4"), so that a
  // printed configuration reloads bit for bit.
  char buffer[32];
  const double magnitude = std::abs(value);
  const bool plain = value == 0.0 || (magnitude >= 1e-4 && magnitude < 1e15);
  const auto [end, error] = plain ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed)
                                  : std::to_chars(buffer, buffer + sizeof buffer, value);
  if (error != std::errc()) return "?";
  return std::string(buffer, end);
}

std::string describe(RealRange range) {
  std::string lo = std::isinf(range.min) ? "(-inf" : "[" + format_value(range.min);
  std::string hi = std::isinf(range.max) ? "inf)" : format_value(range.max) + "]";
  return lo + ", " + hi;
}

std::string describe(IntRange range) {
  return "[" + std::to_string(range.min) + ", " + std::to_string(range.max) + "]";
}

std::string join_key(std::string_view prefix, std::string_view key) {
  if (prefix.empty()) return std::string(key);
  std::string out(prefix);
  out += '.';
  out += key;
  return out;
}

void FieldValidator::real(std::string_view key, double& value, RealRange range,
                          std::string_view unit) {
  const bool finite = std::isfinite(value);
  if (finite && value >= range.min && value <= range.max) return;
  std::string message = join_key(prefix_, key) + " = " + format_value(value) +
                        (finite ? " is out of range" : " is not a finite number") +
                        "; accepted: " + describe(range);
  if (!unit.empty()) message += " " + std::string(unit);
  throw ConfigError(message);
}

void FieldValidator::integer(std::string_view key, int& value, IntRange range) {
  if (value >= range.min && value <= range.max) return;
  throw ConfigError(join_key(prefix_, key) + " = " + std::to_string(value) +
                    " is out of range; accepted: " + describe(range));
}

void FieldValidator::text(std::string_view key, std::string& value,
                          std::initializer_list<std::string_view> allowed) {
  if (allowed.size() == 0) return;  // free text (a path)
  std::string accepted;
  for (std::string_view word : allowed) {
    if (value == word) return;
    accepted += (accepted.empty() ? "" : ", ") + std::string(word);
  }
  throw ConfigError(join_key(prefix_, key) + " = \"" + value + "\" is not accepted; accepted: " +
                    accepted);
}

}  // namespace rcc::core
