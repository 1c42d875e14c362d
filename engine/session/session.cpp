#include "engine/session/session.hpp"

#include <limits>
#include <stdexcept>

#include "engine/session/settings_bridge.hpp"

namespace vantage {
namespace {

// The grid spans the area's bounding box plus the scanner range on every
// side: every return from inside the area lands on it.
planning::GridGeometry grid_for(const ExplorationArea& area, const Config& c) {
  if (area.polygon.size() < 3) throw std::invalid_argument("exploration area: needs at least 3 corners");
  Eigen::Vector2d lo = area.polygon.front(), hi = area.polygon.front();
  for (const auto& p : area.polygon) {
    if (!p.allFinite()) throw std::invalid_argument("exploration area: a corner is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = c.sensor.max_range_m;
  return grid_covering(lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin,
                       c.grid.cell_size_m);
}

}  // namespace

Session::Session(const Config& config, ExplorationArea area, Clock clock)
    : config_(config),
      area_(std::move(area)),
      clock_(std::move(clock)),
      analysis_(analysis_config(config)),
      planner_(planner_config(config)),
      grid_(grid_for(area_, config), projection_params(config)) {
  validate(config_, "session configuration");
}

IngestReport Session::ingest(const RawScan& raw, const PosePrior& prior) {
  IngestReport report;
  StageTimer timer(clock_);
  const auto id = static_cast<std::uint32_t>(scans_.size());
  Scan scan = scan_from_raw(raw, id, prior);  // step 1
  report.time.mesh_s = timer.stop();
  report.registration = register_scan(scan);  // step 3
  report.time.register_s = timer.stop();
  analyse_scan(scan, analysis_, workspace_);  // steps 2 and 4
  report.time.analyse_s = timer.stop();
  grid_.project(scan);  // steps 5 and 6 (C_nc of the touched cells)
  report.time.project_s = timer.stop();
  report.scan_id = id;
  std::uint32_t valid = 0;
  for (const auto f : scan.points.flags) valid += is_valid(f) ? 1u : 0u;
  report.valid_points = valid;
  scans_.push_back(std::move(scan));
  return report;
}

RegistrationRecord Session::register_scan(Scan& scan) {
  // The localization prior is the pose until registration lands in the
  // session (docs/session.md); the record says none was attempted.
  RegistrationRecord r;
  scan.T_world_scan = scan.prior.T_world_sensor;
  return r;
}

Plan Session::plan() {
  if (scans_.empty()) throw std::logic_error("Session::plan: no scan ingested yet");
  Plan p = vantage::plan(grid_, scans_.back().T_world_scan, planner_, config_.seed, plans_);
  ++plans_;
  return p;
}

SessionState Session::state() const {
  SessionState s;
  s.scans = scans_.size();
  s.plans = plans_;
  s.grid = grid_.view();
  s.coverage = coverage(s.grid, area_);
  s.quality = quality_score(s.grid, area_);
  for (const auto& scan : scans_) s.poses.push_back(scan.T_world_scan);
  if (!scans_.empty()) s.T_world_sensor = scans_.back().T_world_scan;
  return s;
}

}  // namespace vantage
