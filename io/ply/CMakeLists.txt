# PLY read / write (binary little-endian and ASCII) and the atomic output file.
vantage_library(NAME io_ply PART_OF io)
