# Scan registration: ICP against the closest previous scans, loop closure, pose graph.
vantage_library(NAME engine_registration PART_OF engine
  DEPS vantage::model vantage::kernels_slam Eigen3::Eigen)
