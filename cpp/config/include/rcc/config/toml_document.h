// Loading and listing a configuration document: any struct with a visit() of its sections
// (rcc/core/params.h) and a validate(): RccConfig (rcc_config.h), or a simulated run's document
// built on it (rcc/apps/sim_run_config.h). Written once, for every document type.
//
//   apply_toml(doc, text, source)   the TOML document `text` (from `source`, named in messages)
//                                   on top of doc; unknown keys, wrong types and bad values
//                                   throw core::ConfigError with "<file>:<line>: " and doc is
//                                   unchanged (a document applies whole or not at all)
//   apply_override(doc, "k=v")      one dotted.key=value override, the value in TOML syntax; a
//                                   bare word is taken as a string (--set formation.leader=srr2k)
//   load_config<Doc>(paths, sets)   the defaults, then each file in order, then each override;
//                                   validated once at the end
//   to_toml(doc)                    every field as "dotted.key = value" lines, in declaration
//                                   order (--print-config; the supervisor hashes it)
//
// Text outside comments must be ASCII (toml++ 3.3.0 reaches undefined behaviour on some
// non-ASCII code points there; found by tests/fuzz/fuzz_toml_config). Not RT safe.
#pragma once

#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "rcc/config/toml_reader.h"
#include "rcc/config/toml_writer.h"

namespace rcc::config {

/// Parses `toml_text` (from `source`); throws core::ConfigError for text that is not valid TOML
/// or holds a non-ASCII character outside a comment.
toml::table parse_toml_document(const std::string& toml_text, const std::string& source);

/// The whole text of a config file; throws core::ConfigError when it cannot be read.
std::string read_config_file(const std::string& path);

/// Splits "dotted.key=value" and hands "key = value" (from source "--set key") to `apply`; when
/// that throws core::ConfigError and the value is a bare word, hands it again quoted. Throws
/// core::ConfigError for an assignment without '=' or key.
void apply_assignment(const std::string& assignment,
                      const std::function<void(const std::string& text, const std::string& source)>& apply);

template <class Document>
void apply_toml(Document& document, const std::string& toml_text, const std::string& source) {
  const toml::table table = parse_toml_document(toml_text, source);
  Document updated = document;
  TomlReader reader(table, "");
  updated.visit(reader);
  reader.reject_unknown_keys();
  document = updated;
}

template <class Document>
void apply_override(Document& document, const std::string& assignment) {
  apply_assignment(assignment, [&document](const std::string& text, const std::string& source) {
    apply_toml(document, text, source);
  });
}

template <class Document>
Document load_config(const std::vector<std::string>& paths,
                     const std::vector<std::string>& overrides = {}) {
  Document document;
  for (const std::string& path : paths) apply_toml(document, read_config_file(path), path);
  for (const std::string& assignment : overrides) apply_override(document, assignment);
  document.validate();
  return document;
}

template <class Document>
std::string to_toml(const Document& document) {
  std::ostringstream out;
  Document copy = document;
  TomlWriter writer(out, "");
  copy.visit(writer);
  return out.str();
}

}  // namespace rcc::config
