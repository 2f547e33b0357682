# rcc_config: TOML -> a validated configuration document (core's plain structs): RccConfig, the
# loader and listing templates over any document type, the JSON Schema. Links toml++ only.
add_library(rcc_config STATIC src/toml_reader.cc src/toml_writer.cc src/toml_document.cc
            src/rcc_config.cc src/schema.cc)
target_include_directories(rcc_config PUBLIC include)
target_link_libraries(rcc_config PUBLIC rcc_core tomlplusplus::tomlplusplus)
