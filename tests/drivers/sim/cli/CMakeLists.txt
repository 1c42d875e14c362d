# End-to-end: the vantage program's `world` and `scan` commands.
if(TARGET vantage)
  vantage_test(NAME drivers_sim_cli DEPS vantage::drivers_sim vantage::model vantage::io_ply)
  add_dependencies(test_drivers_sim_cli vantage)
  target_compile_definitions(test_drivers_sim_cli PRIVATE VANTAGE_CLI="$<TARGET_FILE:vantage>")
endif()
