vantage_test(NAME io_g2o DEPS vantage::io_g2o)
