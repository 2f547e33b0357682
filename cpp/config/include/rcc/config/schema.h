// The JSON Schema (draft-07) of a configuration document, generated from the one declaration:
// the visit() of every config struct (rcc/core/params.h). For each key: its type (number,
// integer, boolean, or one of the allowed words), its unit ("x-unit"), its accepted range
// (minimum, maximum), its default (the struct's member default) and a description built from
// unit and range. Tables reject unknown keys (additionalProperties: false), so an editor that
// validates TOML against it (taplo, VS Code's Even Better TOML) flags a typo as the executive
// would. `rcc-executive --print-schema` prints a simulated run's (rcc/apps/sim_run_config.h);
// tools/gen_references.py adds the prose of config/*.toml.
#pragma once

#include <sstream>
#include <string>
#include <string_view>

#include "rcc/config/schema_writer.h"

namespace rcc::config {

/// The schema of `Document` (its defaults), titled `title`, as pretty-printed JSON text.
template <class Document>
std::string json_schema(std::string_view title) {
  Document defaults;
  std::ostringstream out;
  SchemaWriter::write_table(out, 0, defaults, title);
  out << "\n";
  return out.str();
}

}  // namespace rcc::config
