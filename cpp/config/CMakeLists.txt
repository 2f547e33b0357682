# rcc_config: TOML -> the validated RccConfig (core's plain structs). Links toml++ only.
add_library(rcc_config STATIC src/toml_reader.cc src/rcc_config.cc)
target_include_directories(rcc_config PUBLIC include)
target_link_libraries(rcc_config PUBLIC rcc_core tomlplusplus::tomlplusplus)
