# An installed CMake package, so a robot controller can find_package(vantage).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_targets GLOBAL PROPERTY VANTAGE_INSTALL_TARGETS)
install(TARGETS ${_targets} EXPORT vantageTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_folder kernels engine io drivers)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${_folder}/" DESTINATION include/vantage/${_folder}
    FILES_MATCHING PATTERN "*.hpp" PATTERN "cli" EXCLUDE)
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
