# 6D SLAM kernels: voxel downsampling, kd-tree, normals, point-to-plane ICP,
# SE(3) pose graph relaxed by Levenberg-Marquardt over CHOLMOD.
vantage_library(NAME kernels_slam PART_OF kernels
  DEPS vantage::kernels_core Eigen3::Eigen TBB::tbb nanoflann::nanoflann SuiteSparse::CHOLMOD)
