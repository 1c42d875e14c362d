vantage_test(NAME engine_analysis
  DEPS vantage::engine_analysis vantage::drivers_sim vantage::io_uos TBB::tbb Eigen3::Eigen)
