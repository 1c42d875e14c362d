# The public Engine as a controller uses it (acceptance: whole short runs).
vantage_test(NAME engine_api LABELS acceptance
  DEPS vantage::api vantage::engine_explore vantage::report TBB::tbb)
