# The public embedding interface (<vantage/vantage.hpp>): Settings, Engine,
# its exports, the outputs writer and the simulated robot. Its headers include
# the data model, the driver interfaces and Eigen only; the engine behind them
# is linked, not exposed.
vantage_library(NAME api PART_OF engine
  DEPS vantage::model vantage::drivers_core Eigen3::Eigen
  PRIVATE_DEPS vantage::engine_session vantage::simulation vantage::io_outputs vantage::io_core embree)
