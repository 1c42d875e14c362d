vantage_test(NAME io_ply DEPS vantage::io_ply vantage::kernels_core)
