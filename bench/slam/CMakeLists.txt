find_package(OpenMP REQUIRED COMPONENTS CXX)
vantage_bench(NAME slam
  DEPS vantage::kernels_slam vantage::engine_registration vantage::io_pcd vantage::io_g2o vantage::drivers_sim TBB::tbb OpenMP::OpenMP_CXX)
target_include_directories(bench_slam PRIVATE "${VANTAGE_SOURCE_ROOT}")
