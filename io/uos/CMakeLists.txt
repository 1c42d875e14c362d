# 3DTK "uos" scans (.3d + .pose + .frames) into organized Scans in our frames.
vantage_library(NAME io_uos PART_OF io
  DEPS vantage::model vantage::io_core Eigen3::Eigen)
