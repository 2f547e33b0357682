# The dependency rule, checked on the include lines (docs/design.md §2): run as
#   cmake -DROOT=<source dir> -P include_rules.cmake
# and fails, listing every offending line, when
#   - cpp/core, cpp/config or cpp/executive includes a header of cpp/sim ("rcc/sim/...");
#   - cpp/core includes ODE (<ode/...>), OpenCV (<opencv2/...>), LCM (<lcm/...>, the generated
#     "rcc/<type>_t.hpp") or pybind11 (<pybind11/...>).
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "include_rules.cmake: pass -DROOT=<source dir>")
endif()

set(_sim_pattern "[<\"]rcc/sim/")
set(_core_pattern "[<\"](ode/|opencv2?/|lcm/|pybind11/|rcc/[a-z0-9_]+_t\\.hpp)")
set(_broken "")

function(check_folder folder pattern what)
  file(GLOB_RECURSE _files "${ROOT}/${folder}/*.h" "${ROOT}/${folder}/*.hpp" "${ROOT}/${folder}/*.cc")
  foreach(_file IN LISTS _files)
    file(STRINGS "${_file}" _includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(_line IN LISTS _includes)
      if(_line MATCHES "${pattern}")
        file(RELATIVE_PATH _where "${ROOT}" "${_file}")
        set(_broken "${_broken}\n  ${_where}: ${_line} (${what})")
      endif()
    endforeach()
  endforeach()
  set(_broken "${_broken}" PARENT_SCOPE)
endfunction()

check_folder(cpp/core "${_sim_pattern}" "core includes no sim header")
check_folder(cpp/config "${_sim_pattern}" "config includes no sim header")
check_folder(cpp/executive "${_sim_pattern}" "the executive includes no sim header: its plant comes from a factory")
check_folder(cpp/core "${_core_pattern}" "core includes no ODE, OpenCV, LCM or pybind11 header")

if(NOT _broken STREQUAL "")
  message(FATAL_ERROR "the dependency rule is broken:${_broken}")
endif()
message(STATUS "include rules hold under ${ROOT}")
