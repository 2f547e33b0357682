// The visitor behind json_schema (schema.h): writes the JSON Schema "properties" of a config
// struct from its visit() declarations (rcc/core/params.h), one leaf per field (type, x-unit,
// minimum, maximum, default, description; enum for allowed words) and a nested object per
// section. JSON is written by hand: a tree of objects with string, number and boolean leaves.
#pragma once

#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>

#include "rcc/core/params.h"

namespace rcc::config {

/// `text` as a JSON string literal (quote, backslash and newline escaped).
std::string json_quoted(std::string_view text);

/// One JSON object being written: "key": value pairs, comma-separated, indented.
class ObjectWriter {
 public:
  ObjectWriter(std::ostringstream& out, int indent) : out_(out), indent_(indent) { out_ << "{"; }
  void member(std::string_view key, const std::string& json_value);
  void open(std::string_view key);
  void close();

 private:
  std::ostringstream& out_;
  int indent_;
  bool first_ = true;
};

/// Visits a config struct and writes the "properties" of its table.
class SchemaWriter {
 public:
  SchemaWriter(std::ostringstream& out, int indent) : out_(out), indent_(indent), properties_(out, indent) {}

  void real(std::string_view key, double& value, core::RealRange range, std::string_view unit = "");
  void integer(std::string_view key, int& value, core::IntRange range);
  void flag(std::string_view key, bool& value);
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view> allowed);
  template <class Section>
  void section(std::string_view key, Section& sub) {
    properties_.open(key);
    write_table(out_, indent_ + 2, sub, "");
  }
  void close() { properties_.close(); }

  /// The object of one table: "type": "object", no additional properties, its properties; with
  /// a title, the document's root ("$schema" and "title" first).
  template <class Params>
  static void write_table(std::ostringstream& out, int indent, Params& params, std::string_view title) {
    ObjectWriter table(out, indent);
    if (!title.empty()) {
      table.member("$schema", json_quoted("http://json-schema.org/draft-07/schema#"));
      table.member("title", json_quoted(title));
    }
    table.member("type", json_quoted("object"));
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

}  // namespace rcc::config
