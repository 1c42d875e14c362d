vantage_bench(NAME slam SOURCES bench_slam.cpp icp_pairs.cpp
  DEPS vantage::kernels_slam vantage::engine_registration vantage::io_pcd vantage::io_vtk vantage::io_uos
       vantage::io_g2o vantage::drivers_sim TBB::tbb OpenMP::OpenMP_CXX)
target_include_directories(bench_slam PRIVATE "${VANTAGE_SOURCE_ROOT}")

# Optional peer: Open3D's point-to-plane ICP on the same pairs, in the same run.
find_package(Open3D QUIET)
if(TARGET Open3D::Open3D)
  target_sources(bench_slam PRIVATE bench_open3d_icp.cpp)
  target_compile_definitions(bench_slam PRIVATE VANTAGE_HAVE_OPEN3D)
  target_link_libraries(bench_slam PRIVATE Open3D::Open3D)
  message(STATUS "bench_slam: Open3D ${Open3D_VERSION} found, its ICP runs beside ours")
else()
  message(STATUS "bench_slam: Open3D not found, no peer ICP benchmark")
endif()
