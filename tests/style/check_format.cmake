# cmake -DCLANG_FORMAT=... -DROOT=... -P check_format.cmake
# Fails (listing the files) when a C++ file differs from its clang-format
# layout. Without clang-format it skips (code 77), and fails under CI=true.
if(NOT CLANG_FORMAT OR NOT EXISTS "${CLANG_FORMAT}")
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "clang-format is missing (scripts/setup installs it)")
  endif()
  message("clang-format not found: style not checked")
  cmake_language(EXIT 77)
endif()
file(GLOB_RECURSE files RELATIVE "${ROOT}"
     "${ROOT}/kernels/*.[ch]pp" "${ROOT}/engine/*.[ch]pp" "${ROOT}/io/*.[ch]pp" "${ROOT}/drivers/*.[ch]pp"
     "${ROOT}/tests/*.[ch]pp" "${ROOT}/bench/*.[ch]pp" "${ROOT}/examples/*.[ch]pp")
list(SORT files)
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror --style=file ${files}
                WORKING_DIRECTORY "${ROOT}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE report)
list(LENGTH files checked)
if(NOT rc EQUAL 0)
  # Each finding starts "FILE:LINE:COL: error: code should be clang-formatted".
  string(REGEX MATCHALL "[^\n]+:[0-9]+:[0-9]+: error" findings "${report}")
  set(bad "")
  foreach(line IN LISTS findings)
    string(REGEX REPLACE ":[0-9]+:[0-9]+: error$" "" f "${line}")
    list(APPEND bad "${f}")
  endforeach()
  list(REMOVE_DUPLICATES bad)
  list(JOIN bad "\n  " text)
  message(FATAL_ERROR "not in clang-format's layout (run clang-format -i on them):\n  ${text}")
endif()
message("${checked} files follow .clang-format")
