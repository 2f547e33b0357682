# The TOML loader and the default config files (config/*.toml), on a simulated run's document.
rcc_add_gtest(rcc_config_test
  SOURCES
    rcc_config_test.cc
    default_config_file_test.cc
  LIBS rcc_sim_run_config)
target_include_directories(rcc_config_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../core)
target_compile_definitions(rcc_config_test PRIVATE RCC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
