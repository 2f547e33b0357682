# rcc_config: TOML -> the validated RccConfig (core's plain structs). Links toml++ only.
add_library(rcc_config STATIC src/toml_reader.cc src/rcc_config.cc src/schema.cc)
target_include_directories(rcc_config PUBLIC include)
target_link_libraries(rcc_config PUBLIC rcc_core tomlplusplus::tomlplusplus)
# [world] is sim::WorldConfig (a plain struct, no ODE): only the header of rcc_sim is needed.
target_include_directories(rcc_config PUBLIC ${PROJECT_SOURCE_DIR}/cpp/sim/include)
