vantage_test(NAME io_vtk DEPS vantage::io_vtk)
