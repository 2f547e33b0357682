// JSON Schema of RccConfig from the visit() declarations (see schema.h). Writes JSON by hand:
// the schema is a tree of objects with string, number and boolean leaves.
#include "rcc/config/schema.h"

#include <cmath>
#include <sstream>
#include <string_view>

#include "rcc/config/rcc_config.h"

namespace rcc::config {
namespace {

std::string quoted(std::string_view text) {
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

/// One JSON object being written: "key": value pairs, comma-separated, indented.
class ObjectWriter {
 public:
  ObjectWriter(std::ostringstream& out, int indent) : out_(out), indent_(indent) { out_ << "{"; }
  void member(std::string_view key, const std::string& json_value) {
    out_ << (first_ ? "\n" : ",\n") << std::string(static_cast<std::size_t>(indent_ + 2), ' ')
         << quoted(key) << ": " << json_value;
    first_ = false;
  }
  void open(std::string_view key) {
    out_ << (first_ ? "\n" : ",\n") << std::string(static_cast<std::size_t>(indent_ + 2), ' ')
         << quoted(key) << ": ";
    first_ = false;
  }
  void close() { out_ << "\n" << std::string(static_cast<std::size_t>(indent_), ' ') << "}"; }

 private:
  std::ostringstream& out_;
  int indent_;
  bool first_ = true;
};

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

/// Visits a config struct and writes the "properties" of its table.
class SchemaWriter {
 public:
  SchemaWriter(std::ostringstream& out, int indent) : out_(out), indent_(indent), properties_(out, indent) {}

  void real(std::string_view key, double& value, core::RealRange range, std::string_view unit = "") {
    std::string description = std::string(unit.empty() ? "" : std::string(unit) + "; ") +
                              "accepted " + core::describe(range);
    properties_.member(key, leaf({{"type", quoted("number")},
                                  {"x-unit", unit.empty() ? "" : quoted(unit)},
                                  {"minimum", std::isinf(range.min) ? "" : number(range.min)},
                                  {"maximum", std::isinf(range.max) ? "" : number(range.max)},
                                  {"default", number(value)},
                                  {"description", quoted(description)}},
                                 indent_ + 2));
  }
  void integer(std::string_view key, int& value, core::IntRange range) {
    properties_.member(key, leaf({{"type", quoted("integer")},
                                  {"minimum", std::to_string(range.min)},
                                  {"maximum", std::to_string(range.max)},
                                  {"default", std::to_string(value)},
                                  {"description", quoted("integer; accepted " + core::describe(range))}},
                                 indent_ + 2));
  }
  void flag(std::string_view key, bool& value) {
    properties_.member(key, leaf({{"type", quoted("boolean")},
                                  {"default", value ? "true" : "false"},
                                  {"description", quoted("true or false")}},
                                 indent_ + 2));
  }
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view> allowed) {
    if (allowed.size() == 0) {  // free text
      properties_.member(key, leaf({{"type", quoted("string")},
                                    {"default", quoted(value)},
                                    {"description", quoted("any text (a path; empty: the default)")}},
                                   indent_ + 2));
      return;
    }
    std::string words = "[";
    std::string listed;
    for (std::string_view word : allowed) {
      words += (words.size() > 1 ? ", " : "") + quoted(word);
      listed += (listed.empty() ? "" : ", ") + std::string(word);
    }
    words += "]";
    properties_.member(key, leaf({{"type", quoted("string")},
                                  {"enum", words},
                                  {"default", quoted(value)},
                                  {"description", quoted("one of: " + listed)}},
                                 indent_ + 2));
  }
  template <class Section>
  void section(std::string_view key, Section& sub) {
    properties_.open(key);
    write_table(out_, indent_ + 2, sub, "");
  }
  void close() { properties_.close(); }

  template <class Params>
  static void write_table(std::ostringstream& out, int indent, Params& params, std::string_view title) {
    ObjectWriter table(out, indent);
    if (!title.empty()) {
      table.member("$schema", quoted("http://json-schema.org/draft-07/schema#"));
      table.member("title", quoted(title));
    }
    table.member("type", quoted("object"));
    table.member("additionalProperties", "false");
    table.open("properties");
    SchemaWriter inner(out, indent + 2);
    params.visit(inner);
    inner.close();
    table.close();
  }

 private:
  std::ostringstream& out_;
  int indent_;
  ObjectWriter properties_;
};

}  // namespace

std::string json_schema() {
  RccConfig defaults;
  std::ostringstream out;
  SchemaWriter::write_table(out, 0, defaults, "RCC configuration (rcc-executive --print-schema)");
  out << "\n";
  return out.str();
}

}  // namespace rcc::config
