# GoogleTest suites, one folder per library; each test binary is registered with ctest through
# gtest_discover_tests so every TEST is its own ctest case.
# Every C++ test executable; `make test-sanitize` builds this one target, so a new test can
# never be left out of the sanitizer build.
add_custom_target(rcc_cpp_tests)

function(rcc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  # The tests' own code needs no -O3 (the libraries under test keep the build's flags): -O1 and
  # the framework's headers precompiled once per binary take a third off their compile time.
  target_compile_options(${name} PRIVATE -O1)
  target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  add_dependencies(rcc_cpp_tests ${name})
endfunction()

foreach(_suite core config sim vision executive)
  add_subdirectory(${_suite})
endforeach()

# The dependency rule on the include lines (include_rules.cmake), and a tree that breaks it on
# purpose, so that the check is known to bite.
add_test(NAME include_rules
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
add_test(NAME include_rules_catch_a_leak
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/include_rules_fixture
          -P ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.cmake)
set_tests_properties(include_rules_catch_a_leak PROPERTIES PASS_REGULAR_EXPRESSION
  "core/leaky.h: #include \"rcc/sim/world.h\".*executive/src/leaky.cc: #include \"rcc/sim/world_config.h\".*core/leaky.h: #include <opencv2/core.hpp>")
