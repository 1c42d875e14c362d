vantage_test(NAME io_session_log DEPS vantage::session_log)
