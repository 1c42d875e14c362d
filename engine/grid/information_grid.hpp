// The 2D information grid of paper 3.3 as engine data: structure-of-arrays per
// cell, interest zones per cell in CSR arrays, the navigation map C_nc and the
// Embree occluder scene. It keeps each scan's per-cell summary, so a scan is
// projected once, and after a pose correction it is re-projected by replacing
// its summary: only the cells either version touches are recomputed, each as
// the fold of all summaries in scan-id order (bit-identical to a fresh build).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "engine/grid/occluder_scene.hpp"
#include "engine/model/aligned.hpp"
#include "engine/model/scan.hpp"
#include "kernels/planning/projection.hpp"

namespace vantage {

// The grid's extent and the sets of (13), (14).
struct GridParams {
  double cell_size_m = 0.5;               // Table I: 0.5 m x 0.5 m
  double margin_m = 0.0;                  // the grid spans the exploration area's bounding box plus this
  planning::ProjectionParams projection;  // epsilon_f, epsilon_o
};

// A grid covering [min_x, max_x) x [min_y, max_y) in world metres.
GridGeometry grid_covering(double min_x, double min_y, double max_x, double max_y, double cell_m = 0.5);

// The kernel input for a scan: its points, analysis and interest zones.
planning::ScanInput scan_input(const Scan& scan);

class InformationGrid {
 public:
  // The occluder scene lives on `device` (an Embree device the grid retains);
  // on a device of its own when null.
  explicit InformationGrid(const GridGeometry& geometry, const planning::ProjectionParams& params = {},
                           RTCDevice device = nullptr);

  // Projects a registered scan at scan.T_world_scan (step 5) and updates C_nc
  // for the cells it touched (step 6). Returns those cells. Throws
  // std::invalid_argument when the id is already in the grid.
  const std::vector<std::uint32_t>& project(const Scan& scan);
  // Replaces the contribution of scan.id with the scan seen at T_world_scan.
  const std::vector<std::uint32_t>& reproject(const Scan& scan, const Eigen::Isometry3d& T_world_scan);
  // Takes a scan out again (its cells return to what the other scans say).
  const std::vector<std::uint32_t>& remove(std::uint32_t scan_id);

  bool contains(std::uint32_t scan_id) const { return summaries_.count(scan_id) != 0; }
  std::size_t scans() const { return summaries_.size(); }
  const GridGeometry& geometry() const { return geometry_; }
  planning::CellsView view() const;
  std::span<const float> navmap() const { return nav_; }  // C_nc per cell (15)
  const planning::ScanCells* summary(std::uint32_t scan_id) const;
  std::size_t points_outside() const;

  // The occluder scene, brought up to date with every change so far.
  RTCScene occluders();
  const OccluderScene& occluder_scene() const { return *scene_; }

 private:
  const std::vector<std::uint32_t>& replace(std::uint32_t id, planning::ScanCells* fresh);
  void recompute(const std::vector<std::uint32_t>& cells);
  void rebuild_zones();
  void after_change();
  planning::CellsRef ref();

  GridGeometry geometry_;
  planning::ProjectionParams params_;
  AlignedVector<std::uint32_t> count_, n_pf_, n_po_, n_normal_;
  AlignedVector<float> h_min_, h_max_, sum_f_, sum_b_, sum_ap_, sum_z_;
  AlignedVector<float> nn_xx_, nn_xy_, nn_xz_, nn_yy_, nn_yz_, nn_zz_;
  AlignedVector<float> nav_;
  std::vector<std::uint32_t> zone_begin_;
  std::vector<planning::WorldZone> zones_;
  std::map<std::uint32_t, planning::ScanCells> summaries_;  // by scan id
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint32_t> scene_pending_;
  std::unique_ptr<OccluderScene> scene_;
};

}  // namespace vantage
