vantage_bench(NAME planning
  DEPS vantage::engine_grid vantage::engine_analysis vantage::drivers_sim TBB::tbb embree)
