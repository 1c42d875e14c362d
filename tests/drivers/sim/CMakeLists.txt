vantage_test(NAME drivers_sim DEPS vantage::drivers_sim vantage::model vantage::io_ply TBB::tbb)
