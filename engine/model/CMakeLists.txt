# The data model every layer shares: point and triangle buffers, RawScan and
# PosePrior (the driver contract), Scan, surface labels, the exploration area,
# the drive outcome and the run record. Depends on kernels/core and Eigen only.
vantage_library(NAME model PART_OF engine
  DEPS vantage::kernels_core Eigen3::Eigen)
