vantage_bench(NAME planning SOURCES bench_planning.cpp
  DEPS vantage::config vantage::engine_grid vantage::engine_analysis vantage::drivers_sim TBB::tbb embree)

# gain_diagnosis: a whole simulated exploration with the winner's A(t) split by
# what the world holds over each cell, against what the next scan explored
# (docs/planner.md, "Roofs").
add_executable(gain_diagnosis gain_diagnosis.cpp)
target_link_libraries(gain_diagnosis PRIVATE vantage::engine_explore vantage::engine_session vantage::simulation vantage::api
  TBB::tbb embree)
target_include_directories(gain_diagnosis PRIVATE "${VANTAGE_SOURCE_ROOT}")
vantage_warnings(gain_diagnosis)
