vantage_test(NAME kernels_planning DEPS vantage::kernels_planning TBB::tbb embree)
