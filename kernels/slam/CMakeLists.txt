# 6D SLAM kernels: voxel downsampling, kd-tree, normals, point-to-plane ICP,
# SE(3) pose graph relaxed by Levenberg-Marquardt over CHOLMOD.
vantage_library(NAME kernels_slam PART_OF kernels
  DEPS vantage::kernels_core Eigen3::Eigen TBB::tbb nanoflann::nanoflann SuiteSparse::CHOLMOD)
# The OpenMP runtime (CHOLMOD's): pose_graph.cpp makes CHOLMOD's regions serial
# on the calling thread for the duration of a solve. Linked only: no -fopenmp.
target_link_libraries(vantage_kernels_slam PUBLIC $<LINK_ONLY:OpenMP::OpenMP_CXX>)
