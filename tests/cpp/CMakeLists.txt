# GoogleTest suites, one folder per library; each test binary is registered with ctest through
# gtest_discover_tests so every TEST is its own ctest case.
# Every C++ test executable; `make test-sanitize` builds this one target, so a new test can
# never be left out of the sanitizer build.
add_custom_target(rcc_cpp_tests)

# One precompiled header (gtest, gmock, Eigen) for every test binary, built once and reused by
# each (REUSE_FROM). Its host is an executable so that its flags (-fPIE) are the tests' own.
add_executable(rcc_test_pch test_pch.cc)
target_link_libraries(rcc_test_pch PRIVATE GTest::gmock GTest::gtest_main Eigen3::Eigen)
target_compile_options(rcc_test_pch PRIVATE -O1)
target_precompile_headers(rcc_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>)
add_dependencies(rcc_cpp_tests rcc_test_pch)

function(rcc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  # The tests' own code needs no -O3 (the libraries under test keep the build's flags): -O1 and
  # the shared precompiled header halve their compile time.
  target_compile_options(${name} PRIVATE -O1)
  target_precompile_headers(${name} REUSE_FROM rcc_test_pch)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  add_dependencies(rcc_cpp_tests ${name})
endfunction()

foreach(_suite core config sim vision executive gate)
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
