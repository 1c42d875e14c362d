vantage_test(NAME kernels_slam
  DEPS vantage::kernels_slam vantage::io_pcd vantage::io_vtk vantage::io_g2o vantage::io_uos TBB::tbb)
