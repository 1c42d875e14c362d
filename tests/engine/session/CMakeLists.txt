vantage_test(NAME engine_session
  DEPS vantage::engine_session vantage::engine_explore vantage::session_log vantage::drivers_sim TBB::tbb)
