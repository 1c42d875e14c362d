vantage_test(NAME kernels_analysis
  DEPS vantage::kernels_analysis vantage::engine_analysis vantage::model TBB::tbb)
