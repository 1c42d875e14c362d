# A run's files from the engine's exports: model, maps, reports.
vantage_library(NAME io_outputs PART_OF io
  DEPS vantage::model vantage::io_core vantage::io_ply vantage::io_maps vantage::report vantage::kernels_core)
