# The crash-safe append-only session log (raw scans + priors, fsync'd, CRC-framed).
vantage_library(NAME session_log PART_OF io
  DEPS vantage::model Eigen3::Eigen)
