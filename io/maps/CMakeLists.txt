# Map outputs: ROS map_server PGM + YAML, PNG (libpng), colour ramps, over the
# information grid's geometry (kernels/core/grid_geometry.hpp).
vantage_library(NAME io_maps PART_OF io
  DEPS vantage::io_core vantage::kernels_core PNG::PNG)
