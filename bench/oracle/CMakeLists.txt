# quality_oracle: the best quality score K scans can reach when the planner
# knows the world (an upper reference for the planners; docs/planner.md).
add_executable(quality_oracle quality_oracle.cpp)
target_link_libraries(quality_oracle PRIVATE vantage::engine_session vantage::simulation TBB::tbb)
vantage_warnings(quality_oracle)
