vantage_bench(NAME sim SOURCES bench_sim.cpp DEPS vantage::drivers_sim TBB::tbb)
# Registered scan poses of an exploration run against the simulator's truth
# (docs/slam.md).
add_executable(explore_pose_error explore_pose_error.cpp)
target_link_libraries(explore_pose_error PRIVATE vantage::engine_explore vantage::engine_session vantage::simulation TBB::tbb)
target_include_directories(explore_pose_error PRIVATE "${VANTAGE_SOURCE_ROOT}")
vantage_warnings(explore_pose_error)
