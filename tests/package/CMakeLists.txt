# The embedding interface as a consumer sees it: the public header's include
# closure, and the example controller built and run against the installed
# package (cmake --install into a scratch prefix, find_package(vantage)).
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME Package.PublicHeaderIncludesOnlyTheModelAndEigen
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
          "-DINCLUDES=${PROJECT_BINARY_DIR}/include|${VANTAGE_SOURCE_ROOT}|${_eigen_include}"
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/header -P ${CMAKE_CURRENT_SOURCE_DIR}/check_public_header.cmake)
set_tests_properties(Package.PublicHeaderIncludesOnlyTheModelAndEigen PROPERTIES LABELS "package")
if(TARGET vantage AND TARGET example_controller)
  add_test(NAME Package.ExampleControllerBuildsAndRunsAgainstTheInstalledPackage
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${VANTAGE_SOURCE_ROOT}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/installed -DCXX=${CMAKE_CXX_COMPILER} "-DEIGEN=${_eigen_include}"
            -DVANTAGE=$<TARGET_FILE:vantage> -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_package.cmake)
  set_tests_properties(Package.ExampleControllerBuildsAndRunsAgainstTheInstalledPackage PROPERTIES
    LABELS "package;acceptance" TIMEOUT 900)
endif()
