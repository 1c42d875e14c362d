# liblzf: the test writes binary_compressed files as PCL does.
vantage_test(NAME io_pcd DEPS vantage::io_pcd liblzf::liblzf)
