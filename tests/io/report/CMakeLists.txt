vantage_test(NAME io_report DEPS vantage::report)
