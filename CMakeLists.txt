cmake_minimum_required(VERSION 3.18)
# C is enabled because find_package(HDF5 COMPONENTS C CXX) needs it.
project(capfit VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUILD_TESTING "Build the unit tests" ON)
option(BUILD_BENCHMARKS "Build the benchmarks and the table programs of docs/ (bench/)" OFF)
option(CAPFIT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAPFIT_FUZZ "Build the libFuzzer targets of the readers (tests/fuzz; needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# The instruction set. AVX2 with FMA (x86-64-v3, every x86 server since about 2015) makes a capsule
# solve 1.5 times faster than the compiler's baseline x86-64 (the kernels' arrays and Eigen's
# products; docs/scaling.md, bench/bim_benchmark): the default where the build host runs it.
# A binary for other machines takes their level (-DCAPFIT_ARCH=native, or "" for the compiler's
# default, e.g. for older cluster nodes). AVX-512 (native on some hosts) adds little and makes GCC
# 12 warn inside Eigen.
if(NOT DEFINED CAPFIT_ARCH)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                        CAPFIT_HOST_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  set(capfit_default_arch "")
  if(CAPFIT_HOST_RUNS_X86_64_V3)
    set(capfit_default_arch x86-64-v3)
  endif()
endif()
set(CAPFIT_ARCH "${capfit_default_arch}" CACHE STRING
    "-march value for every target ('' for the compiler's default)")
if(CAPFIT_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${CAPFIT_ARCH}" CAPFIT_ARCH_SUPPORTED_${CAPFIT_ARCH})
  if(NOT CAPFIT_ARCH_SUPPORTED_${CAPFIT_ARCH})
    message(FATAL_ERROR "the compiler does not take -march=${CAPFIT_ARCH} (CAPFIT_ARCH)")
  endif()
  add_compile_options(-march=${CAPFIT_ARCH})
endif()
message(STATUS "capfit: -march=${CAPFIT_ARCH} (CAPFIT_ARCH)")
# Sanitizer reports abort the program (no recovery), so that a test or a fuzzer fails on them.
set(CAPFIT_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                           -fno-omit-frame-pointer)
if(CAPFIT_SANITIZE)
  add_compile_options(${CAPFIT_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()
if(CAPFIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CAPFIT_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  # Everything compiled here carries the fuzzer's coverage instrumentation; only the fuzz
  # targets link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(${CAPFIT_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CapfitHelpers)
include(CapfitOpenCV)

add_subdirectory(forward)
add_subdirectory(inverse)
add_subdirectory(data)
add_subdirectory(apps)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CAPFIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
# bench/: its two table programs with smoke tests are built with the tests, everything else only
# with BUILD_BENCHMARKS.
if(BUILD_TESTING OR BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
