# The installed package a robot controller finds with find_package(vantage):
# the libraries under the vantage:: namespace, a version file, and the public
# headers only, under include/vantage/ with their source paths, plus the entry
# points <vantage/vantage.hpp>, <vantage/explore.hpp>, <vantage/outputs.hpp>,
# <vantage/simulated_robot.hpp> and <vantage/session_log.hpp>.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_targets GLOBAL PROPERTY VANTAGE_INSTALL_TARGETS)
install(TARGETS ${_targets} EXPORT vantageTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The embedding interface and everything it includes (tests/package checks
# that a consumer builds with these alone).
set(VANTAGE_PUBLIC_HEADERS
  engine/api/vantage.hpp engine/api/outputs.hpp engine/api/simulated_robot.hpp
  engine/explore/explore.hpp
  engine/model/aligned.hpp engine/model/drive_outcome.hpp engine/model/exploration_area.hpp
  engine/model/exports.hpp engine/model/fan_geometry.hpp engine/model/key_table.hpp
  engine/model/raw_scan.hpp engine/model/robot_model.hpp engine/model/run_record.hpp
  drivers/base.hpp drivers/laser.hpp drivers/turret.hpp drivers/path_track.hpp
  io/session_log/session_log.hpp)
foreach(_header IN LISTS VANTAGE_PUBLIC_HEADERS)
  get_filename_component(_dir "${_header}" DIRECTORY)
  install(FILES "${PROJECT_SOURCE_DIR}/${_header}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage/${_dir})
endforeach()
get_property(_entries GLOBAL PROPERTY VANTAGE_ENTRY_HEADERS_PROP)
foreach(_entry IN LISTS _entries)
  install(FILES "${_entry}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vantage)
endforeach()

install(EXPORT vantageTargets NAMESPACE vantage:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/vantageConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/vantageConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/vantageConfig.cmake" "${PROJECT_BINARY_DIR}/vantageConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
