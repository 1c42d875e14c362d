# Map outputs: ROS map_server PGM + YAML, PNG (libpng), colour ramps.
vantage_library(NAME io_maps PART_OF io
  DEPS vantage::io_ply PNG::PNG)
