# The layering rules, checked on the source tree and the component manifest.
vantage_test(NAME architecture)
target_compile_definitions(test_architecture PRIVATE VANTAGE_SOURCE_DIR="${VANTAGE_SOURCE_ROOT}")
