#include "engine/grid/information_grid.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace vantage {

using planning::CellSums;

GridGeometry grid_covering(double min_x, double min_y, double max_x, double max_y, double cell_m) {
  if (!(cell_m > 0.0) || !(max_x > min_x) || !(max_y > min_y) || !std::isfinite(max_x - min_x) ||
      !std::isfinite(max_y - min_y))
    throw std::invalid_argument("information grid: bad bounds x [" + std::to_string(min_x) + ", " +
                                std::to_string(max_x) + "] y [" + std::to_string(min_y) + ", " + std::to_string(max_y) +
                                "] or cell size " + std::to_string(cell_m));
  GridGeometry g;
  g.origin_x = min_x;
  g.origin_y = min_y;
  g.cell_m = cell_m;
  const double cols = std::ceil((max_x - min_x) / cell_m), rows = std::ceil((max_y - min_y) / cell_m);
  if (!(cols >= 1.0 && rows >= 1.0 && cols * rows <= 64.0e6))
    throw std::invalid_argument("information grid: " + std::to_string(cols) + " x " + std::to_string(rows) +
                                " cells is more than 64 million");
  g.cols = static_cast<std::uint32_t>(cols);
  g.rows = static_cast<std::uint32_t>(rows);
  return g;
}

planning::ScanInput scan_input(const Scan& scan) {
  const PointBuffer& p = scan.points;
  const InterestZoneBuffer& z = scan.interest_zones;
  planning::ScanInput in;
  in.points = p.view();
  if (p.has_analysis()) {
    in.normals = p.normals();
    in.ground = p.ground;
    in.obstacle = p.obstacle;
    in.quality = p.quality;
  }
  in.zone_cx = z.cx;
  in.zone_cy = z.cy;
  in.zone_cz = z.cz;
  in.zone_nx = z.nx;
  in.zone_ny = z.ny;
  in.zone_nz = z.nz;
  return in;
}

InformationGrid::InformationGrid(const GridGeometry& geometry, const planning::ProjectionParams& params,
                                 RTCDevice device)
    : geometry_(geometry), params_(params) {
  if (geometry_.size() == 0 || !(geometry_.cell_m > 0.0))
    throw std::invalid_argument("information grid: no cells (" + std::to_string(geometry_.cols) + " x " +
                                std::to_string(geometry_.rows) + ", cell " + std::to_string(geometry_.cell_m) + " m)");
  const std::size_t n = geometry_.size();
  for (auto* a : {&count_, &n_pf_, &n_po_, &n_normal_}) a->assign(n, 0);
  for (auto* a : {&sum_f_, &sum_b_, &sum_ap_, &sum_z_, &nn_xx_, &nn_xy_, &nn_xz_, &nn_yy_, &nn_yz_, &nn_zz_, &nav_})
    a->assign(n, 0.0f);
  h_min_.assign(n, CellSums{}.h_min);
  h_max_.assign(n, CellSums{}.h_max);
  zone_begin_.assign(n + 1, 0);
  scene_ = std::make_unique<OccluderScene>(geometry_, device);
}

planning::CellsRef InformationGrid::ref() {
  return planning::CellsRef{count_, h_min_,    h_max_, n_pf_,  sum_f_, n_po_,  sum_b_, sum_ap_,
                            sum_z_, n_normal_, nn_xx_, nn_xy_, nn_xz_, nn_yy_, nn_yz_, nn_zz_};
}

planning::CellsView InformationGrid::view() const {
  planning::CellsView v;
  v.geometry = geometry_;
  v.count = count_;
  v.h_min = h_min_;
  v.h_max = h_max_;
  v.n_pf = n_pf_;
  v.sum_f = sum_f_;
  v.n_po = n_po_;
  v.sum_b = sum_b_;
  v.sum_ap = sum_ap_;
  v.sum_z = sum_z_;
  v.n_normal = n_normal_;
  v.nn_xx = nn_xx_;
  v.nn_xy = nn_xy_;
  v.nn_xz = nn_xz_;
  v.nn_yy = nn_yy_;
  v.nn_yz = nn_yz_;
  v.nn_zz = nn_zz_;
  v.nav = nav_;
  v.zone_begin = zone_begin_;
  v.zones = zones_;
  return v;
}

const planning::ScanCells* InformationGrid::summary(std::uint32_t scan_id) const {
  const auto it = summaries_.find(scan_id);
  return it == summaries_.end() ? nullptr : &it->second;
}

std::size_t InformationGrid::points_outside() const {
  std::size_t n = 0;
  for (const auto& [id, s] : summaries_) n += s.points_outside;
  return n;
}

const std::vector<std::uint32_t>& InformationGrid::project(const Scan& scan) {
  if (contains(scan.id))
    throw std::invalid_argument("information grid: scan " + std::to_string(scan.id) +
                                " is already projected (use reproject)");
  planning::ScanCells fresh;
  planning::summarise_scan(scan_input(scan), scan.T_world_scan, geometry_, params_, fresh);
  const bool newest = summaries_.empty() || summaries_.rbegin()->first < scan.id;
  if (!newest) return replace(scan.id, &fresh);
  // Appending the newest scan: folding it onto every cell equals the full fold.
  const planning::CellsRef r = ref();
  for (std::size_t k = 0; k < fresh.cell.size(); ++k) {
    const std::uint32_t c = fresh.cell[k];
    CellSums s;
    if (count_[c] > 0) {
      s.count = count_[c];
      s.h_min = h_min_[c];
      s.h_max = h_max_[c];
      s.n_pf = n_pf_[c];
      s.sum_f = sum_f_[c];
      s.n_po = n_po_[c];
      s.sum_b = sum_b_[c];
      s.sum_ap = sum_ap_[c];
      s.sum_z = sum_z_[c];
      s.n_normal = n_normal_[c];
      s.nn[0] = nn_xx_[c];
      s.nn[1] = nn_xy_[c];
      s.nn[2] = nn_xz_[c];
      s.nn[3] = nn_yy_[c];
      s.nn[4] = nn_yz_[c];
      s.nn[5] = nn_zz_[c];
    }
    s.fold(fresh.sums[k]);
    r.store(c, s);
  }
  touched_ = fresh.cell;
  summaries_.emplace(scan.id, std::move(fresh));
  after_change();
  return touched_;
}

const std::vector<std::uint32_t>& InformationGrid::reproject(const Scan& scan, const Eigen::Isometry3d& T_world_scan) {
  planning::ScanCells fresh;
  planning::summarise_scan(scan_input(scan), T_world_scan, geometry_, params_, fresh);
  return replace(scan.id, &fresh);
}

const std::vector<std::uint32_t>& InformationGrid::remove(std::uint32_t scan_id) {
  if (!contains(scan_id))
    throw std::invalid_argument("information grid: scan " + std::to_string(scan_id) + " is not in the grid");
  return replace(scan_id, nullptr);
}

const std::vector<std::uint32_t>& InformationGrid::replace(std::uint32_t id, planning::ScanCells* fresh) {
  std::vector<std::uint32_t> cells;
  const auto it = summaries_.find(id);
  if (it != summaries_.end()) cells = it->second.cell;
  if (fresh != nullptr) {
    std::vector<std::uint32_t> merged;
    merged.reserve(cells.size() + fresh->cell.size());
    std::set_union(cells.begin(), cells.end(), fresh->cell.begin(), fresh->cell.end(), std::back_inserter(merged));
    cells.swap(merged);
    summaries_[id] = std::move(*fresh);
  } else if (it != summaries_.end()) {
    summaries_.erase(it);
  }
  recompute(cells);
  touched_ = std::move(cells);
  after_change();
  return touched_;
}

void InformationGrid::recompute(const std::vector<std::uint32_t>& cells) {
  // Each listed cell becomes the fold of every summary, in scan-id order.
  std::vector<CellSums> acc(cells.size());
  for (const auto& [id, s] : summaries_) {
    std::size_t i = 0, j = 0;
    while (i < cells.size() && j < s.cell.size()) {
      if (cells[i] < s.cell[j])
        ++i;
      else if (s.cell[j] < cells[i])
        ++j;
      else
        acc[i++].fold(s.sums[j++]);
    }
  }
  const planning::CellsRef r = ref();
  for (std::size_t i = 0; i < cells.size(); ++i) r.store(cells[i], acc[i]);
}

void InformationGrid::rebuild_zones() {
  std::fill(zone_begin_.begin(), zone_begin_.end(), 0u);
  for (const auto& [id, s] : summaries_)
    for (const std::uint32_t c : s.zone_cell) ++zone_begin_[c + 1];
  for (std::size_t c = 0; c < geometry_.size(); ++c) zone_begin_[c + 1] += zone_begin_[c];
  zones_.resize(zone_begin_.back());
  std::vector<std::uint32_t> fill(zone_begin_.begin(), zone_begin_.end() - 1);
  for (const auto& [id, s] : summaries_)
    for (std::size_t k = 0; k < s.zone_cell.size(); ++k) zones_[fill[s.zone_cell[k]]++] = s.zones[k];
}

void InformationGrid::after_change() {
  if (!touched_.empty()) planning::navigation_map(view(), touched_, nav_);  // step 6, touched cells
  rebuild_zones();
  scene_pending_.insert(scene_pending_.end(), touched_.begin(), touched_.end());
}

RTCScene InformationGrid::occluders() {
  if (!scene_pending_.empty()) {
    std::sort(scene_pending_.begin(), scene_pending_.end());
    scene_pending_.erase(std::unique(scene_pending_.begin(), scene_pending_.end()), scene_pending_.end());
    scene_->update(view(), scene_pending_);
    scene_pending_.clear();
  }
  return scene_->scene();
}

}  // namespace vantage
