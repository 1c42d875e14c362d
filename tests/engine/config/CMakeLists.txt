vantage_test(NAME engine_config DEPS vantage::config vantage::simulation)
target_compile_definitions(test_engine_config PRIVATE
  VANTAGE_SOURCE_DIR="${VANTAGE_SOURCE_ROOT}")
