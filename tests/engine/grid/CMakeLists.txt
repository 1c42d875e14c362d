vantage_test(NAME engine_grid DEPS vantage::engine_grid TBB::tbb embree)
