# Helpers that give every component the same shape. A component is one folder
# with one CMakeLists.txt; its owner lists its sources and dependencies there.

set(VANTAGE_SOURCE_ROOT "${PROJECT_SOURCE_DIR}")
set(VANTAGE_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the real data sets (tests skip without it, fail under CI=true)")

function(vantage_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wno-missing-field-initializers)
  if(VANTAGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# vantage_add_components(FOLDER): add FOLDER and every folder below it that has a
# CMakeLists.txt. A component's CMakeLists.txt never adds subdirectories itself.
function(vantage_add_components folder)
  if(EXISTS "${VANTAGE_SOURCE_ROOT}/${folder}/CMakeLists.txt")
    add_subdirectory("${VANTAGE_SOURCE_ROOT}/${folder}" "${PROJECT_BINARY_DIR}/${folder}")
  endif()
  file(GLOB_RECURSE _lists RELATIVE "${VANTAGE_SOURCE_ROOT}/${folder}"
       CONFIGURE_DEPENDS "${VANTAGE_SOURCE_ROOT}/${folder}/*/CMakeLists.txt")
  list(SORT _lists)
  foreach(_list IN LISTS _lists)
    get_filename_component(_sub "${_list}" DIRECTORY)
    add_subdirectory("${VANTAGE_SOURCE_ROOT}/${folder}/${_sub}" "${PROJECT_BINARY_DIR}/${folder}/${_sub}")
  endforeach()
endfunction()

# vantage_library(NAME n PART_OF kernels|engine|io|drivers [SOURCES ...] [DEPS ...] [PRIVATE_DEPS ...])
# Builds vantage_<n> (alias vantage::<n>); without SOURCES it takes the folder's *.cpp;
# with no .cpp at all it is header-only (INTERFACE). DEPS are public (their
# headers reach the component's users), PRIVATE_DEPS are linked only.
function(vantage_library)
  cmake_parse_arguments(ARG "" "NAME;PART_OF" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  endif()
  set(_t vantage_${ARG_NAME})
  if(ARG_SOURCES)
    add_library(${_t} STATIC ${ARG_SOURCES})
    target_include_directories(${_t} PUBLIC
      $<BUILD_INTERFACE:${VANTAGE_SOURCE_ROOT}> $<INSTALL_INTERFACE:include/vantage>)
    target_link_libraries(${_t} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    vantage_warnings(${_t})
  else()
    add_library(${_t} INTERFACE)
    target_include_directories(${_t} INTERFACE
      $<BUILD_INTERFACE:${VANTAGE_SOURCE_ROOT}> $<INSTALL_INTERFACE:include/vantage>)
    target_link_libraries(${_t} INTERFACE ${ARG_DEPS})
  endif()
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${ARG_NAME})
  if(VANTAGE_SANITIZE AND ARG_SOURCES)
    # An installed sanitized library needs its runtime in the consumer's link.
    target_link_options(${_t} INTERFACE $<INSTALL_INTERFACE:-fsanitize=${VANTAGE_SANITIZE}>)
  endif()
  add_library(vantage::${ARG_NAME} ALIAS ${_t})
  # The component manifest the layering test reads: name, folder, vantage deps.
  file(RELATIVE_PATH _folder "${VANTAGE_SOURCE_ROOT}" "${CMAKE_CURRENT_SOURCE_DIR}")
  set(_entry "${ARG_NAME} ${_folder}")
  foreach(_dep IN LISTS ARG_DEPS ARG_PRIVATE_DEPS)
    if(_dep MATCHES "^vantage::(.+)$")
      string(APPEND _entry " ${CMAKE_MATCH_1}")
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY VANTAGE_COMPONENT_MANIFEST "${_entry}")
  if(ARG_PART_OF)
    set_property(GLOBAL APPEND PROPERTY VANTAGE_PARTS_${ARG_PART_OF} ${_t})
  endif()
  set_property(GLOBAL APPEND PROPERTY VANTAGE_INSTALL_TARGETS ${_t})
endfunction()

# The four public targets: vantage::kernels, ::engine, ::io, ::drivers; and the
# component manifest (one line per component: name, folder, its vantage
# dependencies) that tests/architecture checks the includes against.
function(vantage_finish_aggregates)
  get_property(_manifest GLOBAL PROPERTY VANTAGE_COMPONENT_MANIFEST)
  list(JOIN _manifest "\n" _text)
  file(WRITE "${PROJECT_BINARY_DIR}/vantage_components.txt" "${_text}\n")
  foreach(_folder kernels engine io drivers)
    get_property(_parts GLOBAL PROPERTY VANTAGE_PARTS_${_folder})
    add_library(vantage_${_folder} INTERFACE)
    target_link_libraries(vantage_${_folder} INTERFACE ${_parts})
    set_target_properties(vantage_${_folder} PROPERTIES EXPORT_NAME ${_folder})
    add_library(vantage::${_folder} ALIAS vantage_${_folder})
    set_property(GLOBAL APPEND PROPERTY VANTAGE_INSTALL_TARGETS vantage_${_folder})
  endforeach()
endfunction()

# vantage_test(NAME n SOURCES ... DEPS ... [LABELS ...]): a GoogleTest executable test_<n>.
# Tests read real data through tests/support/data.hpp (VANTAGE_DATA_DIR).
function(vantage_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  endif()
  set(_t test_${ARG_NAME})
  add_executable(${_t} ${ARG_SOURCES})
  target_link_libraries(${_t} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${_t} PRIVATE "${VANTAGE_SOURCE_ROOT}")
  target_compile_definitions(${_t} PRIVATE
    VANTAGE_DATA_DIR="${VANTAGE_DATA_DIR}"
    VANTAGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  vantage_warnings(${_t})
  # Each test carries its suite's name and the suite's labels (e.g. acceptance:
  # `ctest -LE acceptance` is the fast loop). The list goes through
  # gtest_discover_tests' PROPERTIES as one escaped value.
  set(_labels ${ARG_NAME} ${ARG_LABELS})
  string(REPLACE ";" "\\\\\\\\\\\\\\\\;" _labels "${_labels}")
  gtest_discover_tests(${_t} DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    PROPERTIES LABELS "${_labels}")
endfunction()

# vantage_bench(NAME n SOURCES ... DEPS ...): a Google Benchmark executable bench_<n>.
function(vantage_bench)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
  endif()
  set(_t bench_${ARG_NAME})
  add_executable(${_t} ${ARG_SOURCES})
  target_link_libraries(${_t} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${_t} PRIVATE VANTAGE_DATA_DIR="${VANTAGE_DATA_DIR}")
  vantage_warnings(${_t})
endfunction()
