cmake_minimum_required(VERSION 3.21)
project(fractal_planet VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PLANET_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PLANET_BUILD_BENCHMARKS "Build planet-bench (Google Benchmark)" ON)
option(PLANET_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
set(PLANET_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize= takes them: address,undefined or thread")

# Sanitizers apply to everything built here (libraries, tests, tools), so that a report names the
# project's code; a sanitizer finding stops the program (no recovery) so that a test fails on it.
if(PLANET_SANITIZE)
  if(PLANET_SANITIZE MATCHES "thread" AND PLANET_SANITIZE MATCHES "address")
    message(FATAL_ERROR "PLANET_SANITIZE: thread and address cannot be combined")
  endif()
  add_compile_options(-fsanitize=${PLANET_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${PLANET_SANITIZE})
endif()
if(PLANET_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLANET_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback from the libraries too, not only from the fuzz targets' own files.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings for our own targets only.
add_library(planet_warnings INTERFACE)
target_compile_options(planet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

include(GNUInstallDirs)  # install destinations (server/CMakeLists.txt: the viewer)

add_subdirectory(generator)
add_subdirectory(proto)
add_subdirectory(tools/flags)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools/planet)
add_subdirectory(examples)

if(PLANET_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(PLANET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(PLANET_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
