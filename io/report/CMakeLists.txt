# report.json / report.md / trajectory.csv and crash-safe whole-file writes.
vantage_library(NAME report PART_OF io
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
