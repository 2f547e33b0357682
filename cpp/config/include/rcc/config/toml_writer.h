// The listing of a configuration: every field as a "dotted.key = value" line, in declaration
// order, through the same visit() declarations that read it (rcc/core/params.h). Reals print as
// core::format_value does, integers in decimal, flags as true/false, texts as TOML basic strings
// (quote, backslash and control characters escaped, so that a value reads back as itself).
// to_toml (rcc/config/toml_document.h) writes a whole document with it.
#pragma once

#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>

#include "rcc/core/params.h"

namespace rcc::config {

class TomlWriter {
 public:
  TomlWriter(std::ostringstream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  void real(std::string_view key, double& value, core::RealRange, std::string_view = "");
  void integer(std::string_view key, int& value, core::IntRange);
  void flag(std::string_view key, bool& value);
  void text(std::string_view key, std::string& value, std::initializer_list<std::string_view>);

  template <class Section>
  void section(std::string_view key, Section& sub) {
    TomlWriter inner(out_, core::join_key(prefix_, key));
    sub.visit(inner);
  }

 private:
  std::ostringstream& out_;
  std::string prefix_;
};

}  // namespace rcc::config
