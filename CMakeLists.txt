cmake_minimum_required(VERSION 3.25)
project(vantage VERSION 0.1.0 LANGUAGES CXX)

# Release with -O3 unless the caller chose otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(VANTAGE_WERROR "Treat warnings in vantage's own code as errors" ON)
option(VANTAGE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VANTAGE_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(VANTAGE_BUILD_CLI "Build the vantage command-line program" ON)
option(VANTAGE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
set(VANTAGE_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize takes them (address,undefined or thread); empty: none")

# A sanitized build instruments our code and stops at the first report.
if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=${VANTAGE_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${VANTAGE_SANITIZE})
  if(VANTAGE_SANITIZE MATCHES "thread" AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/tsan_ignorelist.txt)
  endif()
endif()
if(VANTAGE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VANTAGE_FUZZ needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every dependency comes from a Debian package (scripts/setup installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(CHOLMOD REQUIRED)          # cmake/FindCHOLMOD.cmake: Debian ships no config
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)
find_package(liblzf REQUIRED)           # PCD binary_compressed
find_package(OpenMP REQUIRED COMPONENTS CXX)  # CHOLMOD's runtime, linked by kernels/slam
if(VANTAGE_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()

include(VantageTargets)                 # vantage_library(), vantage_test(), vantage_bench()

enable_testing()

# Each component is a subfolder with its own CMakeLists.txt (one owner each);
# the four public targets vantage::kernels/engine/io/drivers aggregate them.
# engine/cli (the vantage program) is found the same way and honours VANTAGE_BUILD_CLI.
vantage_add_components(kernels)
vantage_add_components(engine)
vantage_add_components(io)
vantage_add_components(drivers)
vantage_finish_aggregates()

if(VANTAGE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  vantage_add_components(tests)
endif()
if(VANTAGE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  vantage_add_components(bench)
endif()

include(VantageInstall)
