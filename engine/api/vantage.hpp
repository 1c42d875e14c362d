// vantage: the engine a robot's controller embeds. After each stop-and-scan
// the controller hands the engine the scan and the localization prior
// (ingest), asks where to scan next (plan), drives there and says what the
// base did (report_drive), until plan() answers with a stop reason. The
// engine meshes and registers every scan (ICP + a loop-closing pose graph),
// analyses it, keeps the 2D information grid and chooses the next view by the
// paper's utility (1). Its exports are the merged model, the navigation and
// quality maps and the run's record (io/outputs writes them as files).
//
// This header includes the data model and Eigen only. Every call runs its
// parallel work in the tbb::task_arena of the calling thread; the engine sets
// no process-wide state. One Engine is one exploration; calls on one Engine
// must not overlap.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/drive_outcome.hpp"
#include "engine/model/exploration_area.hpp"
#include "engine/model/exports.hpp"
#include "engine/model/key_table.hpp"
#include "engine/model/raw_scan.hpp"
#include "engine/model/run_record.hpp"

struct RTCDeviceTy;  // Embree's device (embree3/rtcore_device.h), for hosts that share one

namespace vantage {

struct RunConfig;

// Every tunable of a run: the keys of docs/configuration.md (the engine's
// sections and the simulator's [sim]). Starts from the defaults; each key is
// checked against its range when set. Throws ConfigError naming the source,
// the line, the key and the value.
class Settings {
 public:
  Settings();
  // TOML text as a configuration file holds it; `source` names it in errors.
  Settings(const std::string& toml_text, const std::string& source);
  static Settings from_file(const std::filesystem::path& path);
  // From the detail layer's configuration (engine/simulation/run_config.hpp);
  // validated and derived.
  explicit Settings(const RunConfig& config);
  ~Settings();
  Settings(const Settings& other);
  Settings& operator=(const Settings& other);

  // One key, e.g. set("planner.w_A", 0.43), set("planner.kind", "greedy").
  void set(const std::string& key, const KeyValue& value, const std::string& source = "Settings::set");
  // planner.w_A, w_Q, w_O, w_C from "wA,wQ,wO,wC".
  void set_weights(const std::string& csv, const std::string& source = "Settings::set_weights");
  std::uint64_t seed() const;
  // The whole configuration as TOML (every key), as the session log records it.
  std::string toml() const;

  const RunConfig& run_config() const { return *config_; }  // the detail layer (engine/simulation)

 private:
  std::unique_ptr<RunConfig> config_;
};

// Monotonic seconds; without one every stage time is 0 and stop.max_time_s is
// ignored. The engine reads no clock of its own.
using Clock = std::function<double()>;

// An Embree device, for a host that shares one between the engine and its own
// ray casting (the simulator). Without one each Engine makes its own.
class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDeviceTy* get() const { return device_; }

 private:
  RTCDeviceTy* device_ = nullptr;
};

// What an ingest did with the scan.
struct IngestSummary {
  std::uint32_t scan_id = 0;
  std::uint32_t valid_points = 0;
  RegistrationRecord registration;  // ICP and loop closure
  std::uint32_t moved_scans = 0;    // earlier scans a loop closure moved (and re-projected)
  double coverage = 0.0;
  double quality = 0.0;
};

// The answer of plan(): where to scan next, or why the exploration is over.
struct NextView {
  StopReason stop = StopReason::none;                                // none: drive the path to the target
  Eigen::Isometry3d T_world_target = Eigen::Isometry3d::Identity();  // the sensor's pose there
  std::vector<Eigen::Vector2d> path;                                 // world x, y, from the robot to the target
  PlanRecord terms;  // the winner's utility, A, Q, O, C and the candidates evaluated
};

struct EngineState {
  std::size_t scans = 0;
  double coverage = 0.0;                 // explored cells of the area / cells of the area
  double quality = 0.0;                  // mean over explored area cells of the cell's mean AP (4.2.1)
  double distance_m = 0.0;               // driven so far, as report_drive was told
  std::vector<Eigen::Isometry3d> poses;  // T_world_scan of every scan, by id, after registration
};

class Engine {
 public:
  // `area`: the part of the site to cover (world x, y). Throws ConfigError on
  // a bad configuration, std::invalid_argument on a bad area.
  Engine(const Settings& settings, ExplorationArea area, Clock clock = {}, const EmbreeDevice* device = nullptr);
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;

  // Steps 1-6 on one stop's scan: points, registration against the earlier
  // scans (a loop closure may move them), analysis, projection onto the grid,
  // navigation map. `acquisition_s`: how long the scan took, for the report.
  // A scan that is rejected (std::invalid_argument: inconsistent sizes) leaves
  // no trace; a failure after registration has begun leaves the engine
  // unusable (later calls throw std::logic_error).
  IngestSummary ingest(const RawScan& raw, const PosePrior& prior, double acquisition_s = 0.0);

  // Steps 7-9 from the latest scan: the stop tests (coverage, scan and time
  // budgets, the winner's utility, no reachable target) and, when none
  // holds, the next view and the path to it. Throws std::logic_error before
  // the first scan.
  NextView plan();

  // What the base did with the last plan's path. A target it did not reach
  // is not chosen again, nor the step it refused; the distance joins the
  // record. `drive_s`: how long the drive took, for the next scan's record.
  void report_drive(const NextView& view, const DriveOutcome& outcome, double drive_s = 0.0);

  EngineState state() const;

  // Exports.
  ModelMesh model() const;         // the merged, registered mesh
  GridMap navigation_map() const;  // C_nc (15) per explored cell
  GridMap quality_map() const;     // mean AP per explored cell
  // The run so far, scan by scan (report.json, report.md, trajectory.csv);
  // `world` names the site in the reports.
  RunRecord record(const std::string& world = "") const;
  // The latest scan's record as it stands (its plan and drive once made).
  // Throws std::logic_error before the first scan.
  const ScanRecord& latest_scan() const;

  const Settings& settings() const;

  // The detail layer for tools and tests (engine/session/session.hpp).
  class Impl;
  const Impl& detail() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage
