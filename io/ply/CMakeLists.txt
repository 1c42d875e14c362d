# PLY read / write (binary little-endian and ASCII).
vantage_library(NAME io_ply PART_OF io DEPS vantage::io_core)
