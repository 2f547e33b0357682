// Loading a configuration document (see toml_document.h).
#include "rcc/config/toml_document.h"

#include <cctype>
#include <cstring>
#include <fstream>

namespace rcc::config {
namespace {

/// toml++ 3.3.0 reaches TOML_UNREACHABLE (undefined behaviour) when it tests a code point in
/// U+00A1..U+0499, U+2D4E..U+3147 or U+FB06..U+FEFE for non-ASCII whitespace, which it does for
/// such a character outside a comment, in strings too (found by tests/fuzz/fuzz_toml_config).
/// Our files need non-ASCII text only in comments: anywhere else it is refused here.
void refuse_bare_non_ascii(const std::string& text, const std::string& source) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral } in = In::kCode;
  int line = 1;
  int column = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++column;
    auto at = [&](const char* word) { return text.compare(i, std::strlen(word), word) == 0; };
    if (in != In::kComment && static_cast<unsigned char>(c) >= 0x80) {
      throw core::ConfigError(source + ": not accepted: a non-ASCII character outside a comment "
                              "(line " + std::to_string(line) + ", column " +
                              std::to_string(column) + "); accepted: ASCII keys, values and strings");
    }
    switch (in) {
      case In::kCode:
        if (c == '#') in = In::kComment;
        else if (at("\"\"\"")) { in = In::kMultiBasic; i += 2; }
        else if (at("'''")) { in = In::kMultiLiteral; i += 2; }
        else if (c == '"') in = In::kBasic;
        else if (c == '\'') in = In::kLiteral;
        break;
      case In::kComment:
        if (c == '\n') in = In::kCode;
        break;
      case In::kBasic:
        if (c == '\\') ++i;
        else if (c == '"' || c == '\n') in = In::kCode;
        break;
      case In::kLiteral:
        if (c == '\'' || c == '\n') in = In::kCode;
        break;
      case In::kMultiBasic:
        if (c == '\\') ++i;
        else if (at("\"\"\"")) { in = In::kCode; i += 2; }
        break;
      case In::kMultiLiteral:
        if (at("'''")) { in = In::kCode; i += 2; }
        break;
    }
    if (c == '\n') {
      ++line;
      column = 0;
    }
  }
}

}  // namespace

toml::table parse_toml_document(const std::string& toml_text, const std::string& source) {
  refuse_bare_non_ascii(toml_text, source);
  try {
    return toml::parse(toml_text, source);
  } catch (const toml::parse_error& error) {
    std::ostringstream message;
    message << source << ": not valid TOML: " << error.description() << " (line "
            << error.source().begin.line << ", column " << error.source().begin.column << ")";
    throw core::ConfigError(message.str());
  }
}

std::string read_config_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw core::ConfigError("cannot read config file " + path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

void apply_assignment(const std::string& assignment,
                      const std::function<void(const std::string& text, const std::string& source)>& apply) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw core::ConfigError("--set " + assignment + ": expected dotted.key=value");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  try {
    apply(key + " = " + value, "--set " + key);
  } catch (const core::ConfigError&) {
    // A bare word is meant as a string (--set formation.leader=srr2k).
    if (value.empty() || value.front() == '"') throw;
    bool bare_word = std::isalpha(static_cast<unsigned char>(value.front())) != 0;
    for (char c : value) {
      bare_word = bare_word && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
    }
    if (!bare_word || value == "true" || value == "false" || value == "nan" || value == "inf") throw;
    apply(key + " = \"" + value + "\"", "--set " + key);
  }
}

}  // namespace rcc::config
