# Acceptance of the analysis against the simulator's labels and the real 3DTK scans.
vantage_test(NAME engine_analysis LABELS acceptance
  DEPS vantage::engine_analysis vantage::drivers_sim vantage::io_uos TBB::tbb Eigen3::Eigen)
