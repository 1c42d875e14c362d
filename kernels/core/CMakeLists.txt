vantage_library(NAME kernels_core PART_OF kernels
  DEPS Eigen3::Eigen TBB::tbb)
