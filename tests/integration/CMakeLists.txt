# End to end: `vantage explore` on the simple world, its outputs read back,
# determinism across thread counts, and bad configurations.
vantage_test(NAME integration DEPS vantage::io_ply vantage::io_maps nlohmann_json::nlohmann_json LABELS integration acceptance)
if(TARGET vantage)
  add_dependencies(test_integration vantage)
endif()
target_compile_definitions(test_integration PRIVATE VANTAGE_SOURCE_DIR="${VANTAGE_SOURCE_ROOT}")
