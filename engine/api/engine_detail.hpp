// The Engine's inside, for tools and tests that need the detail layer (the
// Session, the grid, the registrar). Not part of the installed interface.
#pragma once

#include <optional>

#include "engine/api/vantage.hpp"
#include "engine/session/session.hpp"
#include "engine/simulation/run_config.hpp"

namespace vantage {

class Engine::Impl {
 public:
  Impl(const Settings& settings, ExplorationArea area, Clock clock, RTCDevice device);

  IngestSummary ingest(const RawScan& raw, const PosePrior& prior, double acquisition_s);
  NextView plan();
  void report_drive(const NextView& view, const DriveOutcome& outcome, double drive_s);
  EngineState state() const;
  ModelMesh model() const;
  GridMap navigation_map() const;
  GridMap quality_map() const;
  RunRecord record(const std::string& world) const;
  const ScanRecord& latest_scan() const;

  const Settings& settings() const { return settings_; }
  const Session& session() const { return session_; }

 private:
  double elapsed_s() const { return clock_ ? clock_() - start_s_ : 0.0; }
  GridMap map_of(bool navigation) const;

  Settings settings_;
  Clock clock_;
  double start_s_ = 0.0;
  Session session_;
  RunRecord run_;
  double distance_m_ = 0.0;
  double pending_drive_s_ = 0.0;  // the drive that led to the next scan
};

}  // namespace vantage
