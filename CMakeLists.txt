cmake_minimum_required(VERSION 3.22)
project(ldy VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the renderer and the tracker are unusable in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LDY_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(LDY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LDY_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# Sanitizers for every target (.ci/run builds the test suite with
# address,undefined), and the libFuzzer harnesses of fuzz/ (clang only; they
# imply address,undefined and build only the libraries they parse with).
set(LDY_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined (empty: none)")
option(LDY_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang)" OFF)
if(LDY_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LDY_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT LDY_SANITIZE)
    set(LDY_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(LDY_SANITIZE)
  add_compile_options(-fsanitize=${LDY_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${LDY_SANITIZE} -fno-sanitize-recover=all)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(LDY_NATIVE)
  add_compile_options(-march=native)
endif()
# Bit-identical output must not depend on how the compiler fuses multiply-adds
# in one translation unit versus another.
add_compile_options(-ffp-contract=off)
# sqrt without errno has no branch, so the per-lane loops can vectorise.
add_compile_options(-fno-math-errno)

find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio dnn video tracking aruco)
find_package(spdlog REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
find_package(Torch REQUIRED)
find_package(ONNX REQUIRED)

add_subdirectory(annotations)
add_subdirectory(render)
add_subdirectory(scenes)
add_subdirectory(dataset)
add_subdirectory(tracker)
add_subdirectory(evaluation)
if(LDY_BUILD_FUZZERS)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(training)
add_subdirectory(landing)
add_subdirectory(tools)

if(LDY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Google Benchmark is optional: without it the benchmarks are left out, and the
# build says so.
if(LDY_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark (libbenchmark-dev) not found: bench/ is not built")
  endif()
endif()
