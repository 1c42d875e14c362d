# PCD point clouds (ASCII and binary).
vantage_library(NAME io_pcd PART_OF io DEPS vantage::kernels_core Eigen3::Eigen)
