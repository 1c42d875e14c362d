# The example controller: what a robot integrator copies. Built with the
# tree, and on its own against an installed vantage (tests/package does both):
#   cmake -S drivers/example -B build-example -DCMAKE_PREFIX_PATH=<prefix>
if(NOT DEFINED VANTAGE_SOURCE_ROOT)
  cmake_minimum_required(VERSION 3.25)
  project(vantage_example_controller LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(vantage 0.1 REQUIRED)
endif()
add_executable(example_controller example_controller.cpp)
target_link_libraries(example_controller PRIVATE vantage::api vantage::session_log TBB::tbb)
