vantage_test(NAME io_maps DEPS vantage::io_maps vantage::kernels_core)
