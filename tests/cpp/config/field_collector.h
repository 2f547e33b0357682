// Test helper: every declared field of a config struct as "dotted.key" -> value, through the same
// visit() declarations the loader and the validator use (rcc/core/params.h).
#pragma once

#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <variant>

#include "rcc/core/params.h"

namespace rcc::testing {

using FieldValue = std::variant<double, int, bool, std::string>;
using FieldMap = std::map<std::string, FieldValue>;

class FieldCollector {
 public:
  FieldCollector(FieldMap& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void real(std::string_view key, double& value, core::RealRange, std::string_view = "") {
    out_[core::join_key(prefix_, key)] = value;
  }
  void integer(std::string_view key, int& value, core::IntRange) {
    out_[core::join_key(prefix_, key)] = value;
  }
  void flag(std::string_view key, bool& value) { out_[core::join_key(prefix_, key)] = value; }
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view>) {
    out_[core::join_key(prefix_, key)] = value;
  }
  template <class Section>
  void section(std::string_view key, Section& sub) {
    FieldCollector inner(out_, core::join_key(prefix_, key));
    sub.visit(inner);
  }

 private:
  FieldMap& out_;
  std::string prefix_;
};

template <class Params>
FieldMap collect_fields(Params params) {
  FieldMap out;
  FieldCollector collector(out, "");
  params.visit(collector);
  return out;
}

inline std::string to_string(const FieldValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, double>) return core::format_value(v);
        else return std::to_string(v);
      },
      value);
}

}  // namespace rcc::testing
