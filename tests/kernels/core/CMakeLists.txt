vantage_test(NAME kernels_core DEPS vantage::kernels_core)
