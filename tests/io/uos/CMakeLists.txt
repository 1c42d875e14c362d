vantage_test(NAME io_uos DEPS vantage::io_uos vantage::kernels_core nanoflann::nanoflann)
