# The code follows .clang-format: `clang-format --dry-run --Werror` over every
# C++ file of the tree (scripts/setup installs Debian's clang-format).
find_program(VANTAGE_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME Style.CodeFollowsClangFormat
  COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${VANTAGE_CLANG_FORMAT} -DROOT=${VANTAGE_SOURCE_ROOT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
set_tests_properties(Style.CodeFollowsClangFormat PROPERTIES LABELS "style" SKIP_RETURN_CODE 77)
