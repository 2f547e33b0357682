# rcc-executive, installed onto the environment's PATH (the venv's bin/).
add_executable(rcc-executive rcc_executive_main.cc)
target_link_libraries(rcc-executive PRIVATE rcc_executive CLI11::CLI11)
set_target_properties(rcc-executive PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH ${RCC_LCM_LIBDIR})
if(NOT DEFINED SKBUILD_SCRIPTS_DIR)
  set(SKBUILD_SCRIPTS_DIR bin)
endif()
install(TARGETS rcc-executive RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
