vantage_test(NAME io_pcd DEPS vantage::io_pcd)
