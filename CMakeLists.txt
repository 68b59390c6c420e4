cmake_minimum_required(VERSION 3.18)
project(tandem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TANDEM_BUILD_TESTS "Build the test suite" ON)
option(TANDEM_BUILD_BENCH "Build the benchmarks" ON)
option(TANDEM_BUILD_SLOW_TESTS "Build the test executables labelled slow (scripts/sanitize: OFF)" ON)
option(TANDEM_FUZZ "Build the libFuzzer targets of the io readers (clang++; docs/fuzzing.md)" OFF)
option(TANDEM_LTO "Release builds with g++: link the tandem binary with link-time optimization" ON)
option(TANDEM_STATIC_DEPS "Release builds with g++: link the tandem binary with the static archives of its third-party libraries" ON)

if(TANDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TANDEM_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Every library is instrumented for libFuzzer's coverage and checked by
  # ASan and UBSan (any UB finding aborts); tests/fuzz links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GEOLIB REQUIRED IMPORTED_TARGET geographiclib)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres 2.1 REQUIRED)

# The builds whose tandem binary gets LTO and the static archives (TANDEM_LTO, TANDEM_STATIC_DEPS).
set(TANDEM_RELEASE_GCC OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT TANDEM_FUZZ)
  set(TANDEM_RELEASE_GCC ON)
endif()
include(cmake/TandemStaticDeps.cmake)

# Link-time optimization of the tandem binary (cross-module inlining: the mechanization's geodesy calls,
# the filter's steps; tandem run -e ekf ~4 % faster, the same output bytes). Every library and the apps
# library are compiled to fat LTO objects (GIMPLE and machine code), so only the binary's link runs the
# LTO passes; tests and benchmarks link the machine code as without it.
set(TANDEM_LTO_ACTIVE OFF)
if(TANDEM_LTO AND TANDEM_RELEASE_GCC)
  set(TANDEM_LTO_ACTIVE ON)
endif()

include(cmake/TandemModule.cmake)

if(TANDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Modules in dependency order (each one may only use modules listed before it).
set(TANDEM_MODULES core geodesy imu ins calib ekf preint factors smoother sim io config eval)
foreach(module ${TANDEM_MODULES})
  add_subdirectory(src/${module})
endforeach()

add_subdirectory(apps)

if(TANDEM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(TANDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TANDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
