vantage_bench(NAME sim DEPS vantage::drivers_sim TBB::tbb)
