# GoogleTest suites, one folder per library; each test binary is registered with ctest through
# gtest_discover_tests so every TEST is its own ctest case.
# Every C++ test executable; `make test-sanitize` builds this one target, so a new test can
# never be left out of the sanitizer build.
add_custom_target(rcc_cpp_tests)

function(rcc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  add_dependencies(rcc_cpp_tests ${name})
endfunction()

foreach(_suite core config sim vision executive)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_suite}/CMakeLists.txt)
    add_subdirectory(${_suite})
  endif()
endforeach()
