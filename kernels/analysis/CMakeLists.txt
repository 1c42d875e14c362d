# Scan analysis kernels (paper 3.1.1, 3.2, 3.3.1): mesh, normals and point area,
# ground and obstacle probability, quality, interest zones.
vantage_library(NAME kernels_analysis PART_OF kernels
  DEPS vantage::kernels_core TBB::tbb)
