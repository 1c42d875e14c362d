vantage_test(NAME io_obj DEPS vantage::io_obj)
