# PCD point clouds (ASCII, binary and LZF binary_compressed; liblzf decompresses).
vantage_library(NAME io_pcd PART_OF io DEPS vantage::kernels_core vantage::io_core Eigen3::Eigen
  PRIVATE_DEPS liblzf::liblzf)
