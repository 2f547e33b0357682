# libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined): a small project of its own over
# the sources the targets exercise, so that everything they reach is instrumented (toml++ too,
# header-only here). Configured by `make fuzz` / `make fuzz-smoke` with CMAKE_CXX_COMPILER=clang++-14,
# RCC_LCMGEN_DIR (the main build's generated LCM headers) and RCC_LCM_INCLUDE (lcm_coretypes.h).
#
#   fuzz_command_admission  bytes on RCC_COMMAND / RCC_HEARTBEAT_SUPERVISOR: decode (whole buffer),
#                           mac check, content check, session/seq admission, seq gaps
#   fuzz_toml_config        a TOML document and a --set override into the configuration loader
#   fuzz_fault_command      KIND_INJECT_FAULT: decode, content and fault checks, the schedule it
#                           becomes and its application to samples, link and vision queries
cmake_minimum_required(VERSION 3.25)
project(rcc_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer targets need clang (CMAKE_CXX_COMPILER=clang++-14)")
endif()
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
# -fwrapv as rcc_executive has it (cpp/executive/CMakeLists.txt); UBSan still checks signed
# overflow under -fwrapv, so the one known case, in lcm-gen's decoders, is listed in ignorelist.txt.
add_compile_options(${SANITIZE} -fsanitize=fuzzer-no-link -fwrapv
                    -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/ignorelist.txt)
add_link_options(-fsanitize=address,undefined)
# NDEBUG as in the shipped (Release) build: toml++ 3.3.0 has an internal assert that `[@` trips
# (parser.inl parse_key); compiled out, the parser reports an error, which is what ships.
add_compile_definitions(TOML_HEADER_ONLY=1 RCC_VERSION="fuzz" NDEBUG)

file(GLOB CORE_SOURCES ${ROOT}/cpp/core/src/*.cc)
add_library(rcc_fuzz_lib STATIC
  ${CORE_SOURCES}
  ${ROOT}/cpp/config/src/toml_reader.cc
  ${ROOT}/cpp/config/src/toml_writer.cc
  ${ROOT}/cpp/config/src/toml_document.cc
  ${ROOT}/cpp/config/src/rcc_config.cc
  ${ROOT}/cpp/config/src/schema.cc
  ${ROOT}/cpp/apps/src/sim_run_config.cc
  ${ROOT}/cpp/executive/src/command_verdict.cc
  ${ROOT}/cpp/executive/src/command_rules.cc
  ${ROOT}/cpp/executive/src/command_kinds.cc
  ${ROOT}/cpp/executive/src/command_check.cc
  ${ROOT}/cpp/executive/src/message_auth.cc
  ${ROOT}/cpp/executive/src/seq_gaps.cc)
target_include_directories(rcc_fuzz_lib PUBLIC
  ${ROOT}/cpp/core/include ${ROOT}/cpp/config/include ${ROOT}/cpp/sim/include
  ${ROOT}/cpp/apps/include ${ROOT}/cpp/executive/include ${RCC_LCMGEN_DIR}/cpp ${RCC_LCM_INCLUDE})
target_link_libraries(rcc_fuzz_lib PUBLIC OpenSSL::Crypto Eigen3::Eigen)

foreach(target fuzz_command_admission fuzz_toml_config fuzz_fault_command)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE rcc_fuzz_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
