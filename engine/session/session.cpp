#include "engine/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/session/settings_bridge.hpp"
#include "kernels/slam/icp.hpp"

namespace vantage {
namespace {

// The grid spans the area's bounding box plus grid.margin_m. With no margin
// the planner's terms count only cells of the area: unexplored cells beyond
// the site (where nothing ever returns) would otherwise pull every view to
// the border (docs/session.md).
planning::GridGeometry grid_for(const ExplorationArea& area, const Config& c) {
  if (area.polygon.size() < 3) throw std::invalid_argument("exploration area: needs at least 3 corners");
  Eigen::Vector2d lo = area.polygon.front(), hi = area.polygon.front();
  for (const auto& p : area.polygon) {
    if (!p.allFinite()) throw std::invalid_argument("exploration area: a corner is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = c.grid.margin_m;
  return grid_covering(lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin,
                       c.grid.cell_size_m);
}

slam::IcpParams icp_params(const Config& c) {
  slam::IcpParams p;
  p.source_voxel = {c.slam.voxel_m, c.sensor.min_range_m, c.sensor.max_range_m};
  p.target_voxel = p.source_voxel;
  p.initial_max_distance_m = 2.0 * c.slam.max_correspondence_m;
  p.final_max_distance_m = 0.5 * c.slam.max_correspondence_m;
  p.max_iterations = static_cast<int>(c.slam.max_iterations);
  p.min_fitness = c.slam.min_inlier_ratio;
  return p;
}

const Config& validated(const Config& c) {
  validate(c, "session configuration");
  return c;
}

}  // namespace

Session::Session(const Config& config, ExplorationArea area, Clock clock)
    : config_(validated(config)),
      area_(std::move(area)),
      clock_(std::move(clock)),
      analysis_(analysis_config(config)),
      planner_(planner_config(config)),
      grid_(grid_for(area_, config), projection_params(config)) {}

IngestReport Session::ingest(const RawScan& raw, const PosePrior& prior) {
  IngestReport report;
  StageTimer timer(clock_);
  const auto id = static_cast<std::uint32_t>(scans_.size());
  Scan scan = scan_from_raw(raw, id, prior);  // step 1
  report.time.mesh_s = timer.stop();
  try {
    report.registration = register_scan(scan);  // step 3
    report.time.register_s = timer.stop();
    analyse_scan(scan, analysis_, workspace_);  // steps 2 and 4
    report.time.analyse_s = timer.stop();
    grid_.project(scan);  // steps 5 and 6 (C_nc of the touched cells)
    report.time.project_s = timer.stop();
  } catch (...) {
    icp_points_.resize(scans_.size());  // a rejected scan leaves no trace
    throw;
  }
  report.scan_id = id;
  std::uint32_t valid = 0;
  for (const auto f : scan.points.flags) valid += is_valid(f) ? 1u : 0u;
  report.valid_points = valid;
  scans_.push_back(std::move(scan));
  return report;
}

// Step 3 (paper 3.1.1, after Nuechter et al. 2007): align the new scan by
// point-to-plane ICP against its closest previous scans, started from the
// localization prior. An alignment that fails, or moves the pose further than
// the prior's own uncertainty allows, is not used: the prior stays.
RegistrationRecord Session::register_scan(Scan& scan) {
  RegistrationRecord r;
  scan.T_world_scan = scan.prior.T_world_sensor;
  const slam::IcpParams icp = icp_params(config_);
  icp_points_.push_back(slam::voxel_downsample(
      slam::CloudView{scan.points.x, scan.points.y, scan.points.z}, icp.source_voxel));
  if (!config_.slam.enabled || scans_.empty()) return r;

  const Eigen::Vector3d at = scan.prior.T_world_sensor.translation();
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < scans_.size(); ++i)
    near.emplace_back((scans_[i].T_world_scan.translation() - at).norm(), i);
  std::sort(near.begin(), near.end());
  near.resize(std::min<std::size_t>(near.size(), static_cast<std::size_t>(config_.slam.neighbours)));
  std::vector<Eigen::Vector3d> target;
  for (const auto& [d, i] : near)
    for (const auto& p : icp_points_[i]) target.push_back(scans_[i].T_world_scan * p);
  const slam::IcpTarget prepared = slam::prepare_target(std::move(target), icp);
  const slam::IcpResult res = slam::align(icp_points_.back(), prepared, scan.prior.T_world_sensor, icp);

  r.attempted = true;
  r.converged = res.success;
  r.fitness = res.fitness;
  r.inlier_ratio = static_cast<double>(res.correspondences) / std::max<std::size_t>(1, res.source_points);
  const double moved = (res.T_target_source.translation() - at).norm();
  const double allowed = 4.0 * std::hypot(scan.prior.sigma_xy_m, scan.prior.sigma_z_m) + 0.25;
  if (res.success && res.fitness >= config_.slam.min_inlier_ratio && moved <= allowed) {
    scan.T_world_scan = res.T_target_source;
    r.correction_m = moved;
  } else {
    r.converged = false;
  }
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
