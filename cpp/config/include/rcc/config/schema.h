// The JSON Schema (draft-07) of RCC's configuration, generated from the one declaration: the
// visit() of every config struct (rcc/core/params.h). For each key: its type (number, integer,
// boolean, or one of the allowed words), its unit ("x-unit"), its accepted range (minimum,
// maximum), its default (the struct's member default) and a description built from unit and
// range. Tables reject unknown keys (additionalProperties: false), so an editor that validates
// TOML against it (taplo, VS Code's Even Better TOML) flags a typo as the executive would.
// `rcc-executive --print-schema` prints it; tools/gen_references.py adds the prose of config/*.toml.
#pragma once

#include <string>

namespace rcc::config {

/// The schema of RccConfig, as pretty-printed JSON text.
std::string json_schema();

}  // namespace rcc::config
