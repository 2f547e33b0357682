// Reads a TOML table into a config struct through its visit() declaration (rcc/core/params.h).
//
// Keys absent from the table keep their current value. A key of the wrong type (a string where a
// number is declared, a float where an integer is) or a key the struct does not declare throws
// core::ConfigError naming the dotted key, and the file and line of the value
// ("config/rcc.toml:12: ..."; toml++ keeps each node's source). Integers are accepted for
// real-valued fields. Ranges and allowed words are checked as each value is read.
#pragma once

#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "rcc/core/params.h"

namespace rcc::config {

/// Throws core::ConfigError with "<file>:<line>: " of `node` before `message`.
[[noreturn]] void fail_at(const toml::node& node, const std::string& message);

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string prefix)
      : table_(table), prefix_(std::move(prefix)) {}

  void real(std::string_view key, double& value, core::RealRange range, std::string_view unit = "");
  void integer(std::string_view key, int& value, core::IntRange range);
  void flag(std::string_view key, bool& value);
  void text(std::string_view key, std::string& value,
            std::initializer_list<std::string_view> allowed);

  template <class Section>
  void section(std::string_view key, Section& sub) {
    declared_.insert(std::string(key));
    const toml::node* node = table_.get(key);
    if (node == nullptr) return;
    const toml::table* inner = node->as_table();
    if (inner == nullptr) {
      fail_at(*node, core::join_key(prefix_, key) + " must be a table ([" + core::join_key(prefix_, key) + "])");
    }
    TomlReader reader(*inner, core::join_key(prefix_, key));
    sub.visit(reader);
    reader.reject_unknown_keys();
  }

  /// Throws if the table holds a key that no visit() call declared.
  void reject_unknown_keys() const;

 private:
  const toml::node* find(std::string_view key);

  const toml::table& table_;
  std::string prefix_;
  std::set<std::string, std::less<>> declared_;
};

}  // namespace rcc::config
