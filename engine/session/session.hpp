// The Session owns all state of one exploration (paper Fig. 1): the scan
// store, the 2D information grid with its navigation map, and the plans made
// so far. ingest() runs steps 1-6 on a raw scan, plan() steps 7-9. It opens no
// file and reads no clock of its own; same config and inputs give the same
// state bit for bit at any thread count.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/analysis/analyse_scan.hpp"
#include "engine/config/config.hpp"
#include "engine/grid/information_grid.hpp"
#include "engine/grid/planner.hpp"
#include "engine/model/exploration_area.hpp"
#include "engine/model/raw_scan.hpp"
#include "engine/model/run_record.hpp"
#include "engine/model/scan.hpp"
#include "engine/registration/scan_registration.hpp"
#include "engine/session/clock.hpp"

namespace vantage {

struct IngestReport {
  std::uint32_t scan_id = 0;
  std::uint32_t valid_points = 0;
  RegistrationRecord registration;         // summary, as report.json records it
  RegistrationReport slam;                 // every kept ICP edge and the relaxation, if any
  std::vector<std::uint32_t> reprojected;  // earlier scans a loop closure moved, re-projected
  StageTimes time;                         // mesh, register, analyse, project (with re-projection), navmap
};

struct SessionState {
  std::size_t scans = 0;
  std::size_t plans = 0;
  double coverage = 0.0;  // explored cells of the area / cells of the area (docs/decisions.md)
  double quality = 0.0;   // mean over explored area cells of the cell's mean AP (4.2.1)
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();  // latest scan
  std::vector<Eigen::Isometry3d> poses;                              // T_world_scan of every scan, by id
  planning::CellsView grid;                                          // valid until the next ingest()
};

class Session {
 public:
  // `area` is the part of the world to cover; the grid spans its bounding
  // box plus grid.margin_m. Throws ConfigError on a bad configuration. The
  // Session keeps its own derived copy of `config` (derive()). Its occluder
  // scene lives on `device` (retained), else on an Embree device of its own.
  Session(const Config& config, ExplorationArea area, Clock clock = {}, RTCDevice device = nullptr);

  // Steps 1-6: points, registration against the previous scans (with loop
  // closure: earlier scans may move and are re-projected), analysis,
  // projection onto the grid, navigation map. A raw scan that is rejected
  // (std::invalid_argument) leaves no trace. A failure after registration
  // has begun leaves the Session unusable: later calls throw std::logic_error.
  IngestReport ingest(const RawScan& raw, const PosePrior& prior);

  // Steps 7-9 from the latest scan's pose, its height moved onto the map's
  // ground around it, limited to the exploration area and away from refused
  // targets (PlanLimits). Throws std::logic_error before the first scan.
  Plan plan();

  // The base could not follow the path to `target_xy` (world x, y): later
  // plans neither choose nor cross the cells within planner.refused_radius_m of it.
  void refuse_target(const Eigen::Vector2d& target_xy);
  const std::vector<Eigen::Vector2d>& refused_targets() const { return refused_; }
  // The base stopped on this path (world x, y, robot first). The next plan,
  // from the scan taken where it stopped, blocks the path cells within
  // refused_step_m ahead of that point for every later plan.
  void refuse_path(std::span<const Eigen::Vector2d> waypoints);
  const std::vector<std::uint32_t>& refused_step_cells() const { return refused_steps_; }

  SessionState state() const;
  // Estimated peak memory while a scan of `next_beams` is taken
  // (engine/config/memory_budget.hpp), and whether another scan like the
  // latest stays within run.memory_budget_mb.
  double memory_after(double next_beams) const;
  bool another_scan_fits() const;
  const Config& config() const { return config_; }  // as derived
  const ExplorationArea& area() const { return area_; }
  const std::vector<Scan>& scans() const { return scans_; }
  const InformationGrid& grid() const { return grid_; }
  const ScanRegistrar& registrar() const { return registrar_; }

 private:
  RegistrationRecord register_latest(IngestReport& report);
  void require_usable(const char* what) const;

  Config config_;
  ExplorationArea area_;
  Clock clock_;
  AnalysisWorkspace workspace_;
  InformationGrid grid_;
  std::vector<std::uint8_t> explorable_;  // cells of the area: A(t) and the frontier count no others
  ScanRegistrar registrar_;
  std::vector<Scan> scans_;
  std::vector<Eigen::Vector2d> refused_;       // targets the base could not reach
  std::vector<Eigen::Vector2d> stopped_path_;  // the last refused path, until the next plan places the stop
  std::vector<std::uint32_t> refused_steps_;   // cells the base could not enter from where it stood
  std::string failure_;                        // set when an ingest failed half-way
  std::size_t plans_ = 0;
  double held_bytes_ = 0.0, held_beams_ = 0.0;  // estimated memory of the scans held
};

}  // namespace vantage
