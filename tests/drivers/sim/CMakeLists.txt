vantage_test(NAME drivers_sim DEPS vantage::drivers_sim vantage::engine_core vantage::io_ply TBB::tbb)
