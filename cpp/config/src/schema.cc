// The JSON Schema writer (see schema_writer.h).
#include "rcc/config/schema_writer.h"

#include <cmath>

namespace rcc::config {
namespace {

std::string number(double value) { return core::format_value(value); }

std::string leaf(std::initializer_list<std::pair<std::string_view, std::string>> members, int indent) {
  std::ostringstream out;
  ObjectWriter object(out, indent);
  for (const auto& [key, value] : members) {
    if (!value.empty()) object.member(key, value);
  }
  object.close();
  return out.str();
}

}  // namespace

std::string json_quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void ObjectWriter::member(std::string_view key, const std::string& json_value) {
  out_ << (first_ ? "\n" : ",\n") << std::string(static_cast<std::size_t>(indent_ + 2), ' ')
       << json_quoted(key) << ": " << json_value;
  first_ = false;
}

void ObjectWriter::open(std::string_view key) {
  out_ << (first_ ? "\n" : ",\n") << std::string(static_cast<std::size_t>(indent_ + 2), ' ')
       << json_quoted(key) << ": ";
  first_ = false;
}

void ObjectWriter::close() { out_ << "\n" << std::string(static_cast<std::size_t>(indent_), ' ') << "}"; }

void SchemaWriter::real(std::string_view key, double& value, core::RealRange range, std::string_view unit) {
  std::string description = std::string(unit.empty() ? "" : std::string(unit) + "; ") +
                            "accepted " + core::describe(range);
  properties_.member(key, leaf({{"type", json_quoted("number")},
                                {"x-unit", unit.empty() ? "" : json_quoted(unit)},
                                {"minimum", std::isinf(range.min) ? "" : number(range.min)},
                                {"maximum", std::isinf(range.max) ? "" : number(range.max)},
                                {"default", number(value)},
                                {"description", json_quoted(description)}},
                               indent_ + 2));
}

void SchemaWriter::integer(std::string_view key, int& value, core::IntRange range) {
  properties_.member(key, leaf({{"type", json_quoted("integer")},
                                {"minimum", std::to_string(range.min)},
                                {"maximum", std::to_string(range.max)},
                                {"default", std::to_string(value)},
                                {"description", json_quoted("integer; accepted " + core::describe(range))}},
                               indent_ + 2));
}

void SchemaWriter::flag(std::string_view key, bool& value) {
  properties_.member(key, leaf({{"type", json_quoted("boolean")},
                                {"default", value ? "true" : "false"},
                                {"description", json_quoted("true or false")}},
                               indent_ + 2));
}

void SchemaWriter::text(std::string_view key, std::string& value,
                        std::initializer_list<std::string_view> allowed) {
  if (allowed.size() == 0) {  // free text
    properties_.member(key, leaf({{"type", json_quoted("string")},
                                  {"default", json_quoted(value)},
                                  {"description", json_quoted("any text (a path; empty: the default)")}},
                                 indent_ + 2));
    return;
  }
  std::string words = "[";
  std::string listed;
  for (std::string_view word : allowed) {
    words += (words.size() > 1 ? ", " : "") + json_quoted(word);
    listed += (listed.empty() ? "" : ", ") + std::string(word);
  }
  words += "]";
  properties_.member(key, leaf({{"type", json_quoted("string")},
                                {"enum", words},
                                {"default", json_quoted(value)},
                                {"description", json_quoted("one of: " + listed)}},
                               indent_ + 2));
}

}  // namespace rcc::config
