// The listing of a configuration (see toml_writer.h).
#include "rcc/config/toml_writer.h"

#include <cstdio>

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

}  // namespace

void TomlWriter::real(std::string_view key, double& value, core::RealRange, std::string_view) {
  out_ << core::join_key(prefix_, key) << " = " << core::format_value(value) << "\n";
}

void TomlWriter::integer(std::string_view key, int& value, core::IntRange) {
  out_ << core::join_key(prefix_, key) << " = " << value << "\n";
}

void TomlWriter::flag(std::string_view key, bool& value) {
  out_ << core::join_key(prefix_, key) << " = " << (value ? "true" : "false") << "\n";
}

void TomlWriter::text(std::string_view key, std::string& value, std::initializer_list<std::string_view>) {
  out_ << core::join_key(prefix_, key) << " = \"" << toml_escaped(value) << "\"\n";
}

}  // namespace rcc::config
