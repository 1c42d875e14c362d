# The public embedding interface (<vantage/vantage.hpp>): Settings, Engine,
# its exports, the outputs writer and the simulated robot. Its headers include
# the data model, the driver interfaces and Eigen only; the engine behind them
# is linked, not exposed.
vantage_library(NAME api PART_OF engine
  DEPS vantage::model vantage::drivers_core Eigen3::Eigen
  PRIVATE_DEPS vantage::engine_session vantage::simulation vantage::io_outputs vantage::io_core embree)

# The entry points <vantage/NAME.hpp>: one-line forwarding headers, generated
# beside the build and installed under include/vantage (cmake/VantageInstall.cmake).
set(_entries vantage engine/api/vantage.hpp explore engine/explore/explore.hpp outputs engine/api/outputs.hpp
             simulated_robot engine/api/simulated_robot.hpp session_log io/session_log/session_log.hpp)
set(_files "")
while(_entries)
  list(POP_FRONT _entries _name _header)
  set(_file "${PROJECT_BINARY_DIR}/include/vantage/${_name}.hpp")
  file(CONFIGURE OUTPUT "${_file}" CONTENT "// vantage's public interface: ${_header}.\n#pragma once\n\n#include \"${_header}\"\n")
  list(APPEND _files "${_file}")
endwhile()
set_property(GLOBAL PROPERTY VANTAGE_ENTRY_HEADERS_PROP "${_files}")
target_include_directories(vantage_api PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
