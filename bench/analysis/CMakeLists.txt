vantage_bench(NAME analysis
  DEPS vantage::engine_analysis vantage::kernels_analysis vantage::model vantage::drivers_sim TBB::tbb)
target_include_directories(bench_analysis PRIVATE "${VANTAGE_SOURCE_ROOT}")
