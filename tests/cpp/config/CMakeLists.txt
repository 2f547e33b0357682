# The TOML loader and the default config file (config/rcc.toml).
rcc_add_gtest(rcc_config_test
  SOURCES
    rcc_config_test.cc
    default_config_file_test.cc
  LIBS rcc_config)
target_include_directories(rcc_config_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
target_compile_definitions(rcc_config_test PRIVATE RCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
