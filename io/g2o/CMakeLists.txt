# g2o SE(3) pose graphs.
vantage_library(NAME io_g2o PART_OF io DEPS vantage::kernels_core vantage::io_core Eigen3::Eigen)
