# Information grid projection, navigation map (12)-(15), candidates, trajectory
# cost (23), view terms A (16)-(18), Q (19)-(22), O (11) and utility (1).
vantage_library(NAME kernels_planning PART_OF kernels
  DEPS vantage::kernels_core Eigen3::Eigen TBB::tbb embree)
