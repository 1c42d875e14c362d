#include "engine/session/session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/config/memory_budget.hpp"
#include "engine/grid/grid_window.hpp"
#include "engine/model/input_checks.hpp"

namespace vantage {
namespace {

// The grid spans the area's bounding box plus grid.margin_m. With no margin
// the planner's terms count only cells of the area: unexplored cells beyond
// the site (where nothing ever returns) would otherwise pull every view to
// the border (docs/session.md).
GridGeometry grid_for(const ExplorationArea& area, const GridParams& grid, const Config& config) {
  check_exploration_area(area);
  Eigen::Vector2d lo = area.polygon.front(), hi = area.polygon.front();
  for (const auto& p : area.polygon) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = grid.margin_m;
  // Checked before the grid allocates anything.
  const double cells = std::ceil((hi.x() - lo.x() + 2 * margin) / grid.cell_size_m) *
                       std::ceil((hi.y() - lo.y() + 2 * margin) / grid.cell_size_m);
  const double need = memory::peak_bytes(cells, 0.0, 0.0, 0.0);
  const bool too_many = !(cells <= static_cast<double>(config.max_grid_cells));
  if (too_many || !(need <= config.memory_budget_mb * 1e6)) {
    std::ostringstream m;
    m << "grid.cell_size_m = " << grid.cell_size_m << " over the exploration area's " << (hi.x() - lo.x()) << " x "
      << (hi.y() - lo.y()) << " m with grid.margin_m = " << margin << ": " << cells / 1e6 << " million cells";
    if (too_many)
      m << ", over run.max_grid_cells = " << config.max_grid_cells;
    else
      m << " need about " << memory::megabytes(need) << ", over run.memory_budget_mb = " << config.memory_budget_mb;
    throw ConfigError(m.str());
  }
  return grid_covering(lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin, grid.cell_size_m);
}

// The robot's pose with its height moved onto the map's ground around it
// (the median h_min of the explored cells within `radius_m`, plus the sensor
// height). The planner takes the robot's ground from the pose; a DGPS height
// error (sigma 0.1 m) or registration drift in z leaves that 0.3-0.4 m above
// the cells around the robot, every first step then reads as steeper than
// theta_max (23) and no candidate is reachable (docs/session.md). Fewer than
// three explored cells: the pose as it is.
Eigen::Isometry3d on_map_ground(const Eigen::Isometry3d& T_world_sensor, const planning::CellsView& g,
                                double sensor_height_m, double radius_m) {
  const GridGeometry& geo = g.geometry;
  const Eigen::Vector3d p = T_world_sensor.translation();
  std::vector<float> h;
  for_cells_within(geo, p.x(), p.y(), radius_m, [&](std::uint32_t k) {
    if (g.count[k] > 0) h.push_back(g.h_min[k]);
  });
  if (h.size() < 3) return T_world_sensor;
  const auto mid = h.begin() + static_cast<std::ptrdiff_t>(h.size() / 2);
  std::nth_element(h.begin(), mid, h.end());
  Eigen::Isometry3d T = T_world_sensor;
  T.translation().z() = static_cast<double>(*mid) + sensor_height_m;
  return T;
}

// The cells of `path` (x, y polyline) from `skip_m` beyond its point closest
// to `here` to `ahead_m` further along it, in order, the cell under `here`
// left out.
std::vector<std::uint32_t> cells_ahead(const GridGeometry& geo, const std::vector<Eigen::Vector2d>& path,
                                       const Eigen::Vector2d& here, double skip_m, double ahead_m) {
  std::vector<std::uint32_t> out;
  if (path.empty() || !(ahead_m > 0.0)) return out;
  // The closest point: segment k, fraction t.
  std::size_t seg = 0;
  double frac = 0.0, best = (path.front() - here).squaredNorm();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector2d d = path[k + 1] - path[k];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((here - path[k]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double e = (path[k] + t * d - here).squaredNorm();
    if (e < best) best = e, seg = k, frac = t;
  }
  const std::uint32_t own = geo.cell_at(here.x(), here.y());
  const double step = 0.25 * geo.cell_m;
  double skip = skip_m, left = ahead_m;
  for (std::size_t k = seg; k + 1 < path.size() && left > 0.0; ++k, frac = 0.0) {
    const Eigen::Vector2d d = path[k + 1] - path[k];
    const double len = d.norm();
    for (double s = frac * len; s <= len && left > 0.0; s += step) {
      if (skip > 0.0) {
        skip -= step;
        continue;
      }
      left -= step;
      const Eigen::Vector2d p = path[k] + (len > 0.0 ? s / len : 0.0) * d;
      const std::uint32_t c = geo.cell_at(p.x(), p.y());
      if (c != no_cell && c != own && std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
  }
  return out;
}

Config validated_and_derived(const Config& c) {
  validate(c, "session configuration");
  Config d = c;
  derive(d);
  return d;
}

}  // namespace

Session::Session(const Config& config, ExplorationArea area, Clock clock, RTCDevice device)
    : config_(validated_and_derived(config)),
      area_(std::move(area)),
      clock_(std::move(clock)),
      grid_(grid_for(area_, config_.grid, config_), config_.grid.projection, device),
      explorable_(area_mask(grid_.geometry(), area_)),
      registrar_(config_.slam) {}

double Session::memory_after(double next_beams) const {
  const GridGeometry& g = grid_.geometry();
  return memory::peak_bytes(static_cast<double>(g.cols) * g.rows, held_bytes_, held_beams_, next_beams);
}

bool Session::another_scan_fits() const {
  if (scans_.empty()) return true;
  const FanGeometry& f = scans_.back().fan;
  return memory_after(static_cast<double>(f.rows) * f.cols) <= config_.memory_budget_mb * 1e6;
}

void Session::require_usable(const char* what) const {
  if (!failure_.empty())
    throw std::logic_error(std::string("Session::") + what + ": the session is unusable after a failed ingest (" +
                           failure_ + ")");
}

IngestReport Session::ingest(const RawScan& raw, const PosePrior& prior) {
  require_usable("ingest");
  IngestReport report;
  StageTimer timer(clock_);
  const auto id = static_cast<std::uint32_t>(scans_.size());
  const double beams = static_cast<double>(raw.fan.rows) * raw.fan.cols;
  if (!(beams <= static_cast<double>(config_.max_beams_per_scan)))
    throw std::invalid_argument("raw scan " + std::to_string(raw.sequence) + ": " + std::to_string(raw.fan.rows) +
                                " x " + std::to_string(raw.fan.cols) +
                                " beams, over run.max_beams_per_scan = " + std::to_string(config_.max_beams_per_scan));
  const double need = memory_after(beams);
  if (!(need <= config_.memory_budget_mb * 1e6))
    throw std::invalid_argument(
        "raw scan " + std::to_string(raw.sequence) + ": " + std::to_string(raw.fan.rows) + " x " +
        std::to_string(raw.fan.cols) + " beams would bring the engine to about " + memory::megabytes(need) +
        ", over run.memory_budget_mb = " + (std::ostringstream() << config_.memory_budget_mb).str());
  scans_.push_back(scan_from_raw(raw, id, prior));  // step 1; a bad raw scan throws here, leaving no trace
  held_bytes_ += memory::held_bytes(beams);
  held_beams_ += beams;
  report.time.mesh_s = timer.lap();
  try {
    report.registration = register_latest(report);  // step 3
    report.time.register_s = timer.lap();
    Scan& scan = scans_.back();
    analyse_scan(scan, config_.analysis, workspace_);  // steps 2 and 4
    report.time.analyse_s = timer.lap();
    grid_.project(scan);  // steps 5 and 6 (C_nc of the touched cells)
    // A loop closure moved earlier scans: their cells follow the new poses.
    for (const std::uint32_t j : report.reprojected) grid_.reproject(scans_[j], scans_[j].T_world_scan);
    report.time.project_s = timer.lap();
  } catch (const std::exception& e) {
    // The registrar (and perhaps the grid) already hold this scan: no way back.
    failure_ = "scan " + std::to_string(id) + ": " + e.what();
    throw;
  }
  report.scan_id = id;
  std::uint32_t valid = 0;
  for (const auto f : scans_.back().points.flags) valid += is_valid(f) ? 1u : 0u;
  report.valid_points = valid;
  return report;
}

// Step 3 (paper 3.1.1, after Nuechter et al. 2007): ScanRegistrar aligns the
// new scan by point-to-plane ICP against its closest previous scans, adds the
// edges to the pose graph and, on a loop closure, relaxes the graph and
// writes the corrected pose into every scan. Scans whose pose changed are
// listed for re-projection. With slam.enabled false the prior is the pose.
RegistrationRecord Session::register_latest(IngestReport& report) {
  RegistrationRecord r;
  Scan& scan = scans_.back();
  scan.T_world_scan = scan.prior.T_world_sensor;
  if (!config_.slam.enabled) return r;

  std::vector<Eigen::Isometry3d> before;
  before.reserve(scans_.size() - 1);
  for (std::size_t j = 0; j + 1 < scans_.size(); ++j) before.push_back(scans_[j].T_world_scan);
  report.slam = registrar_.add(scans_);
  for (std::uint32_t j = 0; j < before.size(); ++j)
    if (!(before[j].matrix() == scans_[j].T_world_scan.matrix())) report.reprojected.push_back(j);

  const RegistrationReport& rep = report.slam;
  r.attempted = rep.attempts > 0;
  r.converged = r.attempted && rep.registered;  // the first scan is placed, not registered
  if (!rep.edges.empty()) {                     // the first kept edge placed the scan
    const slam::IcpResult& placed = rep.edges.front().icp;
    r.fitness = placed.fitness;
    r.inlier_ratio = static_cast<double>(placed.correspondences) / std::max<std::size_t>(1, placed.source_points);
  }
  for (const auto& e : rep.edges) r.loop_closures += e.loop ? 1u : 0u;
  r.correction_m = (scan.T_world_scan.translation() - scan.prior.T_world_sensor.translation()).norm();
  return r;
}

Plan Session::plan() {
  require_usable("plan");
  if (scans_.empty()) throw std::logic_error("Session::plan: no scan ingested yet");
  const SessionParams& params = config_.session;
  const Eigen::Isometry3d T_world_sensor =
      on_map_ground(scans_.back().T_world_scan, grid_.view(), config_.sensor.height_m, params.ground_radius_m);
  // A refused target the robot stands near (it stopped just short) blocks
  // nothing: its disk would wall the robot in.
  std::vector<Eigen::Vector2d> away;
  const Eigen::Vector2d here = T_world_sensor.translation().head<2>();
  for (const auto& t : refused_)
    if ((t - here).norm() > params.refused_radius_m + grid_.geometry().cell_m) away.push_back(t);
  const std::vector<std::uint8_t> refused_disks =
      away.empty() ? std::vector<std::uint8_t>{} : disk_mask(grid_.geometry(), away, params.refused_radius_m);
  std::vector<std::uint8_t> blocked = refused_disks;
  if (!stopped_path_.empty()) {
    // The base backed up along the path before this scan: the step it
    // refused lies that far beyond the robot.
    for (const std::uint32_t c :
         cells_ahead(grid_.geometry(), stopped_path_, here, params.base_backup_m, params.refused_step_m))
      if (std::find(refused_steps_.begin(), refused_steps_.end(), c) == refused_steps_.end())
        refused_steps_.push_back(c);
    stopped_path_.clear();
  }
  const std::uint32_t own = grid_.geometry().cell_at(here.x(), here.y());
  for (const std::uint32_t c : refused_steps_) {
    if (c == own) continue;  // the robot stands there
    if (blocked.empty()) blocked.assign(grid_.geometry().size(), 0);
    blocked[c] = 1;
  }
  Plan p =
      vantage::plan(grid_, T_world_sensor, config_.planner, config_.seed, plans_, PlanLimits{explorable_, blocked});
  if (!p.found && !refused_steps_.empty()) {
    // The refused steps wall the robot in: forget them and try every way again.
    refused_steps_.clear();
    blocked = refused_disks;
    p = vantage::plan(grid_, T_world_sensor, config_.planner, config_.seed, plans_, PlanLimits{explorable_, blocked});
  }
  ++plans_;
  return p;
}

void Session::refuse_target(const Eigen::Vector2d& target_xy) {
  if (!target_xy.allFinite()) throw std::invalid_argument("Session::refuse_target: target is not finite");
  refused_.push_back(target_xy);
}

void Session::refuse_path(std::span<const Eigen::Vector2d> waypoints) {
  for (const auto& w : waypoints)
    if (!w.allFinite()) throw std::invalid_argument("Session::refuse_path: a waypoint is not finite");
  if (config_.session.refused_step_m > 0.0) stopped_path_.assign(waypoints.begin(), waypoints.end());
}

SessionState Session::state() const {
  SessionState s;
  s.scans = scans_.size();
  s.plans = plans_;
  s.grid = grid_.view();
  s.coverage = coverage(s.grid, explorable_);  // explorable_ = area_mask(grid, area_)
  s.quality = quality_score(s.grid, explorable_);
  for (const auto& scan : scans_) s.poses.push_back(scan.T_world_scan);
  if (!scans_.empty()) s.T_world_sensor = scans_.back().T_world_scan;
  return s;
}

}  // namespace vantage
