// TOML -> config struct, with type and unknown-key checks (see toml_reader.h).
#include "rcc/config/toml_reader.h"

#include <sstream>

namespace rcc::config {
namespace {

std::string node_text(const toml::node& node) {
  std::ostringstream out;
  node.visit([&out](const auto& value) { out << value; });
  return out.str();
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

}  // namespace

[[noreturn]] void fail_at(const toml::node& node, const std::string& message) {
  // "config/rcc.toml:12: control.drive.kp_cmps_per_lbfin = ..." — the file and line of the value;
  // an override (--set) is its own source and needs no line.
  const toml::source_region& where = node.source();
  std::string prefix;
  if (where.path && !where.path->empty() && where.path->rfind("--set", 0) != 0) {
    prefix = *where.path + ":" + std::to_string(where.begin.line) + ": ";
  }
  throw core::ConfigError(prefix + message);
}

const toml::node* TomlReader::find(std::string_view key) {
  declared_.insert(std::string(key));
  return table_.get(key);
}

void TomlReader::real(std::string_view key, double& value, core::RealRange range,
                      std::string_view unit) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  double read = 0.0;
  if (auto as_float = node->value_exact<double>()) {
    read = *as_float;
  } else if (auto as_int = node->value_exact<int64_t>()) {
    read = static_cast<double>(*as_int);
  } else {
    fail_at(*node, core::join_key(prefix_, key) + " = " + node_text(*node) +
                       " has the wrong type: expected a number" +
                       (unit.empty() ? "" : " in " + std::string(unit)) + ", got " + type_name(*node));
  }
  // Range and finiteness at once, so that no invalid value is ever applied.
  try {
    core::FieldValidator(prefix_).real(key, read, range, unit);
  } catch (const core::ConfigError& error) {
    fail_at(*node, error.what());
  }
  value = read;
}

void TomlReader::integer(std::string_view key, int& value, core::IntRange range) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  auto as_int = node->value_exact<int64_t>();
  if (!as_int) {
    fail_at(*node, core::join_key(prefix_, key) + " = " + node_text(*node) +
                       " has the wrong type: expected an integer, got " + type_name(*node));
  }
  if (*as_int < range.min || *as_int > range.max) {
    fail_at(*node, core::join_key(prefix_, key) + " = " + std::to_string(*as_int) +
                       " is out of range; accepted: " + core::describe(range));
  }
  value = static_cast<int>(*as_int);
}

void TomlReader::flag(std::string_view key, bool& value) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  auto as_bool = node->value_exact<bool>();
  if (!as_bool) {
    fail_at(*node, core::join_key(prefix_, key) + " = " + node_text(*node) +
                       " has the wrong type: expected true or false, got " + type_name(*node));
  }
  value = *as_bool;
}

void TomlReader::text(std::string_view key, std::string& value,
                      std::initializer_list<std::string_view> allowed) {
  const toml::node* node = find(key);
  if (node == nullptr) return;
  auto as_string = node->value_exact<std::string>();
  if (!as_string) {
    fail_at(*node, core::join_key(prefix_, key) + " = " + node_text(*node) +
                       " has the wrong type: expected a string, got " + type_name(*node));
  }
  std::string read = *as_string;
  try {
    core::FieldValidator(prefix_).text(key, read, allowed);
  } catch (const core::ConfigError& error) {
    fail_at(*node, error.what());
  }
  value = read;
}

void TomlReader::reject_unknown_keys() const {
  for (const auto& [key, node] : table_) {
    if (declared_.count(key.str()) != 0) continue;
    std::string known;
    for (const std::string& name : declared_) known += (known.empty() ? "" : ", ") + name;
    fail_at(node, "unknown key " + core::join_key(prefix_, key.str()) +
                      (known.empty() ? "" : "; known keys here: " + known));
  }
}

}  // namespace rcc::config
