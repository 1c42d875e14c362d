// The run's reports: report.json (machine-readable; every wall-clock number
// under the one top-level `timing` key, so the rest is bit-identical across
// runs and thread counts), report.md (for people) and trajectory.csv.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/model/run_record.hpp"

namespace vantage::io {

nlohmann::json report_json(const RunRecord& run);

// The summary in the layout of the paper's Table III and the stage times in
// the layout of Table X.
std::string report_markdown(const RunRecord& run);

// One row per scan pose and per path point, in driving order:
// kind,scan,x,y,z,yaw_deg,distance_m  (kind = scan | path; a path row's scan is
// the view it leads to; distance on scan rows is the total driven so far, on path rows the metres along that path from
// its first point).
std::string trajectory_csv(const RunRecord& run);

// Writes report.json, report.md and trajectory.csv into `dir` (which must
// exist), each atomically.
void write_reports(const std::filesystem::path& dir, const RunRecord& run);

}  // namespace vantage::io
