# Legacy VTK points and libpointmatcher-style CSV clouds and transform lists.
vantage_library(NAME io_vtk PART_OF io DEPS vantage::kernels_core vantage::io_core Eigen3::Eigen)
