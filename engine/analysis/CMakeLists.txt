# Engine-level scan analysis: runs the analysis kernels in order on a Scan.
vantage_library(NAME engine_analysis PART_OF engine
  DEPS vantage::model vantage::kernels_analysis Eigen3::Eigen)
