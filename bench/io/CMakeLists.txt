vantage_bench(NAME io DEPS vantage::io_ply vantage::io_uos vantage::io_maps vantage::kernels_core TBB::tbb)
