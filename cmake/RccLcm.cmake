# LCM comes from the `lcm` wheel on PyPI (pinned in pyproject.toml), the same install serving C++
# (liblcm, headers, CMake config), Python (the lcm module), lcm-gen, lcm-logger and lcm-spy.
#
# Generates, at build time, from lcm_types/*.lcm:
#   rcc_lcmtypes_cpp   INTERFACE target with the C++ headers <rcc/*.hpp>
#   the Python package `rcc` (installed beside rcc_supervisor in the wheel)
#   rcc_lcmtypes.jar   when a JDK is present, for lcm-spy (installed to rcc_supervisor/java/)
# and, from lcm_types/channels.txt, <rcc_channels.h> and rcc_supervisor/_channels.py.

execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import lcm, os; print(os.path.dirname(os.path.dirname(os.path.abspath(lcm.__file__))))"
  OUTPUT_VARIABLE RCC_LCM_SITE OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _rcc_lcm_found)
if(NOT _rcc_lcm_found EQUAL 0)
  message(FATAL_ERROR "The Python package `lcm` is not importable by ${Python_EXECUTABLE}; "
                      "run `make` (it installs the pinned lcm wheel into .venv).")
endif()
find_package(lcm 1.5 REQUIRED CONFIG PATHS ${RCC_LCM_SITE}/lib/lcm/cmake NO_DEFAULT_PATH)
set(RCC_LCM_LIBDIR ${RCC_LCM_SITE}/lib)
set(RCC_LCM_JAR ${RCC_LCM_SITE}/share/java/lcm.jar)
message(STATUS "LCM ${lcm_VERSION} from ${RCC_LCM_SITE}")

set(RCC_LCM_SOURCE_DIR ${CMAKE_SOURCE_DIR}/lcm_types)
set(RCC_LCM_GEN_DIR ${CMAKE_BINARY_DIR}/lcmgen)
# The Python side of the build tree: ${RCC_PYTHONPATH}/rcc (types) and
# ${RCC_PYTHONPATH}/rcc_supervisor/{_core*.so,_channels.py}. With PYTHONPATH=python:${RCC_PYTHONPATH}
# the package runs from the source tree (rcc_supervisor/__init__.py extends its __path__).
set(RCC_PYTHONPATH ${CMAKE_BINARY_DIR}/pythonpath)
file(GLOB RCC_LCM_FILES CONFIGURE_DEPENDS ${RCC_LCM_SOURCE_DIR}/*.lcm)

set(_cpp_out "")
set(_py_out "")
set(_java_out "")
foreach(_lcm ${RCC_LCM_FILES})
  get_filename_component(_name ${_lcm} NAME_WE)
  list(APPEND _cpp_out ${RCC_LCM_GEN_DIR}/cpp/rcc/${_name}.hpp)
  list(APPEND _py_out ${RCC_PYTHONPATH}/rcc/${_name}.py)
  list(APPEND _java_out ${RCC_LCM_GEN_DIR}/java/rcc/${_name}.java)
endforeach()

find_package(Java 17 COMPONENTS Development)
set(_java_flags "")
if(Java_FOUND)
  set(_java_flags --java --jpath ${RCC_LCM_GEN_DIR}/java)
else()
  set(_java_out "")
endif()

add_custom_command(
  OUTPUT ${_cpp_out} ${_py_out} ${RCC_PYTHONPATH}/rcc/__init__.py ${_java_out}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${RCC_LCM_GEN_DIR}/cpp ${RCC_PYTHONPATH}/rcc ${RCC_LCM_GEN_DIR}/java
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RCC_LCM_GEN_DIR}/cpp ${RCC_PYTHONPATH}
  COMMAND $<TARGET_FILE:lcm-gen> --cpp --cpp-std=c++11 --cpp-hpath ${RCC_LCM_GEN_DIR}/cpp
          --python --ppath ${RCC_PYTHONPATH} ${_java_flags} ${RCC_LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -DDIR=${RCC_LCM_GEN_DIR}/cpp -P ${CMAKE_CURRENT_LIST_DIR}/RccLcmPatch.cmake
  DEPENDS ${RCC_LCM_FILES} ${CMAKE_CURRENT_LIST_DIR}/RccLcmPatch.cmake
  COMMENT "lcm-gen: C++, Python and (with a JDK) Java types from lcm_types/"
  VERBATIM)
add_custom_target(rcc_lcmtypes_gen ALL DEPENDS ${_cpp_out} ${_py_out})

add_library(rcc_lcmtypes_cpp INTERFACE)
add_dependencies(rcc_lcmtypes_cpp rcc_lcmtypes_gen)
target_include_directories(rcc_lcmtypes_cpp INTERFACE ${RCC_LCM_GEN_DIR}/cpp ${RCC_LCM_GEN_DIR}/channels)
target_link_libraries(rcc_lcmtypes_cpp INTERFACE lcm)

# Channel names: one table, two languages.
file(STRINGS ${RCC_LCM_SOURCE_DIR}/channels.txt _channel_lines REGEX "^[A-Z]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RCC_LCM_SOURCE_DIR}/channels.txt)
set(_h "// Generated from lcm_types/channels.txt by cmake/RccLcm.cmake. Do not edit.\n#pragma once\n\nnamespace rcc::channels {\n")
set(_py "\"\"\"LCM channel names, generated from lcm_types/channels.txt at build time.\"\"\"\n\n")
set(_py_all "")
foreach(_line ${_channel_lines})
  string(REGEX MATCH "^([A-Z0-9_]+)[ \t]+([a-z0-9_]+)" _m "${_line}")
  set(_cname ${CMAKE_MATCH_1})
  string(APPEND _h "inline constexpr const char* k${_cname} = \"${_cname}\";  // ${CMAKE_MATCH_2}\n")
  string(APPEND _py "${_cname} = \"${_cname}\"\n")
  string(APPEND _py_all "${_cname}: \"${CMAKE_MATCH_2}\",\n    ")
endforeach()
string(APPEND _h "}  // namespace rcc::channels\n")
string(APPEND _py "\n# channel -> lcm type name\nTYPES = {\n    ${_py_all}}\n")
file(CONFIGURE OUTPUT ${RCC_LCM_GEN_DIR}/channels/rcc_channels.h CONTENT "${_h}")
file(CONFIGURE OUTPUT ${RCC_PYTHONPATH}/rcc_supervisor/_channels.py CONTENT "${_py}")

install(DIRECTORY ${RCC_PYTHONPATH}/rcc DESTINATION . FILES_MATCHING PATTERN "*.py")
install(FILES ${RCC_PYTHONPATH}/rcc_supervisor/_channels.py DESTINATION rcc_supervisor)

if(Java_FOUND)
  include(UseJava)
  add_jar(rcc_lcmtypes_jar SOURCES ${_java_out} INCLUDE_JARS ${RCC_LCM_JAR}
          OUTPUT_NAME rcc_lcmtypes)
  add_dependencies(rcc_lcmtypes_jar rcc_lcmtypes_gen)
  install_jar(rcc_lcmtypes_jar DESTINATION rcc_supervisor/java)
else()
  message(STATUS "No JDK: the Java LCM types (for lcm-spy) are not built")
endif()
