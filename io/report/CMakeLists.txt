# report.json / report.md / trajectory.csv from the run record.
vantage_library(NAME report PART_OF io
  DEPS vantage::model vantage::io_core Eigen3::Eigen nlohmann_json::nlohmann_json)
