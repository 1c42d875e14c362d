#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/api/engine_detail.hpp"
#include "engine/config/config_file.hpp"
#include "io/core/files.hpp"

namespace vantage {
namespace {

PlanRecord plan_record(const Plan& p) {
  PlanRecord r;
  r.found = p.found;
  std::uint32_t reachable = 0;
  for (const auto u : p.reachable) reachable += u ? 1u : 0u;
  r.candidates = reachable;
  if (!p.found || p.winner < 0) return r;
  const auto w = static_cast<std::size_t>(p.winner);
  const Eigen::Vector3d t = p.T_world_target.translation();
  const Eigen::Matrix3d R = p.T_world_target.rotation();
  r.target_x = t.x();
  r.target_y = t.y();
  r.target_yaw = std::atan2(R(1, 0), R(0, 0));
  r.utility = p.u[w];
  r.gain_A = p.raw[w].A;
  r.quality_Q = p.raw[w].Q;
  r.interest_O = p.raw[w].O;
  r.cost_C = p.C[w];
  for (std::size_t i = 0; i < p.path.size(); ++i) {
    r.path.push_back({p.path[i].x(), p.path[i].y()});
    if (i > 0) r.path_length_m += std::hypot(p.path[i].x() - p.path[i - 1].x(), p.path[i].y() - p.path[i - 1].y());
  }
  return r;
}

// The stop tests that need no plan: covered (paper 4), the budgets.
StopReason stop_before_plan(const SessionState& state, const StopParams& stop, double elapsed_s, bool timed,
                            bool fits_another) {
  if (state.coverage > stop.coverage) return StopReason::coverage;
  if (static_cast<std::int64_t>(state.scans) >= stop.max_scans) return StopReason::scan_budget;
  if (stop.max_time_s > 0.0 && timed && elapsed_s >= stop.max_time_s) return StopReason::time_budget;
  if (!fits_another) return StopReason::memory_budget;
  return StopReason::none;
}

}  // namespace

// ---- Settings --------------------------------------------------------------

Settings::Settings() : config_(std::make_unique<RunConfig>()) { derive(*config_); }

Settings::Settings(const std::string& toml_text, const std::string& source)
    : config_(std::make_unique<RunConfig>(parse_run_config(toml_text, source))) {}

Settings::Settings(const RunConfig& config) : config_(std::make_unique<RunConfig>(config)) {
  validate(*config_, "settings");
  derive(*config_);
}

Settings Settings::from_file(const std::filesystem::path& path) {
  std::string text;
  try {
    text = io::read_text_file(path);
  } catch (const io::FileError& e) {
    throw ConfigError(e.what());
  }
  return Settings(text, path.string());
}

Settings::~Settings() = default;
Settings::Settings(const Settings& other) : config_(std::make_unique<RunConfig>(*other.config_)) {}
Settings& Settings::operator=(const Settings& other) {
  *config_ = *other.config_;
  return *this;
}

void Settings::set(const std::string& key, const KeyValue& value, const std::string& source) {
  RunConfig updated = *config_;
  const KeyTable table = run_config_keys(updated);
  const std::size_t dot = key.find('.');
  const KeyTable::Key* k = dot == std::string::npos ? nullptr : table.find(key.substr(0, dot), key.substr(dot + 1));
  if (k == nullptr) throw ConfigError(source + ": unknown key " + key);
  KeyValue v = value;
  if (k->kind == KeyTable::Kind::real && std::holds_alternative<std::int64_t>(v))
    v = static_cast<double>(std::get<std::int64_t>(v));
  const bool fits = (k->kind == KeyTable::Kind::real && std::holds_alternative<double>(v)) ||
                    (k->kind == KeyTable::Kind::integer && std::holds_alternative<std::int64_t>(v)) ||
                    (k->kind == KeyTable::Kind::boolean && std::holds_alternative<bool>(v)) ||
                    (k->kind == KeyTable::Kind::choice && std::holds_alternative<std::string>(v));
  if (!fits) throw ConfigError(source + ": key " + key + " must be " + k->allowed);
  const std::string problem = k->set(v);
  if (!problem.empty()) throw ConfigError(source + ": key " + key + problem);
  validate(updated, source);
  derive(updated);
  *config_ = updated;
}

void Settings::set_weights(const std::string& csv, const std::string& source) {
  RunConfig updated = *config_;
  vantage::set_weights(updated.engine, csv, source);
  *config_ = updated;
}

std::uint64_t Settings::seed() const { return config_->engine.seed; }
std::string Settings::toml() const { return to_toml(*config_); }

// ---- EmbreeDevice ----------------------------------------------------------

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice("verbose=0")) {
  if (device_ == nullptr) throw std::runtime_error("Embree: cannot create a device");
}
EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

// ---- Engine ----------------------------------------------------------------

Engine::Impl::Impl(const Settings& settings, ExplorationArea area, Clock clock, RTCDevice device)
    : settings_(settings),
      clock_(std::move(clock)),
      start_s_(clock_ ? clock_() : 0.0),
      session_(settings.run_config().engine, std::move(area), clock_, device) {}

IngestSummary Engine::Impl::ingest(const RawScan& raw, const PosePrior& prior, double acquisition_s) {
  const IngestReport ingest = session_.ingest(raw, prior);
  ScanRecord rec;
  rec.index = ingest.scan_id;
  rec.valid_points = ingest.valid_points;
  rec.registration = ingest.registration;
  rec.time.scan_s = acquisition_s;
  rec.time.mesh_s = ingest.time.mesh_s;
  rec.time.register_s = ingest.time.register_s;
  rec.time.analyse_s = ingest.time.analyse_s;
  rec.time.project_s = ingest.time.project_s;
  rec.time.navmap_s = ingest.time.navmap_s;
  rec.time.drive_s = pending_drive_s_;
  pending_drive_s_ = 0.0;
  rec.T_world_prior = prior.T_world_sensor;
  rec.T_world_scan = session_.scans().back().T_world_scan;
  rec.distance_m = distance_m_;
  const SessionState state = session_.state();
  rec.coverage = state.coverage;
  rec.quality = state.quality;
  run_.scans.push_back(rec);
  IngestSummary s;
  s.scan_id = rec.index;
  s.valid_points = rec.valid_points;
  s.registration = rec.registration;
  s.moved_scans = static_cast<std::uint32_t>(ingest.reprojected.size());
  s.coverage = state.coverage;
  s.quality = state.quality;
  return s;
}

NextView Engine::Impl::plan() {
  if (run_.scans.empty()) throw std::logic_error("Engine::plan: no scan ingested yet");
  const StopParams& stop = session_.config().stop;
  const SessionState state = session_.state();
  NextView view;
  view.stop = stop_before_plan(state, stop, elapsed_s(), static_cast<bool>(clock_), session_.another_scan_fits());
  ScanRecord& rec = run_.scans.back();
  if (view.stop == StopReason::none) {
    const double t0 = clock_ ? clock_() : 0.0;
    const Plan p = session_.plan();
    rec.time.plan_s = clock_ ? clock_() - t0 : 0.0;
    rec.plan = plan_record(p);
    view.terms = rec.plan;
    view.stop = stop_reason(p, state.coverage, stop);
    if (view.stop == StopReason::none) {
      view.T_world_target = p.T_world_target;
      for (const auto& w : p.path) view.path.emplace_back(w.x(), w.y());
    }
  }
  run_.stop_reason = view.stop;
  return view;
}

void Engine::Impl::report_drive(const NextView& view, const DriveOutcome& outcome, double drive_s) {
  if (run_.scans.empty() || view.stop != StopReason::none)
    throw std::logic_error("Engine::report_drive: no planned path to report on");
  ScanRecord& rec = run_.scans.back();
  rec.driven = true;
  rec.drive = outcome;
  distance_m_ += outcome.distance_m;
  pending_drive_s_ = drive_s;
  // The base refused the path or stopped short: the map says drivable, the
  // base says not. Later plans leave that target and that step alone.
  if (!outcome.reached) {
    session_.refuse_target({view.terms.target_x, view.terms.target_y});
    session_.refuse_path(view.path);
  }
}

EngineState Engine::Impl::state() const {
  const SessionState s = session_.state();
  EngineState out;
  out.scans = s.scans;
  out.coverage = s.coverage;
  out.quality = s.quality;
  out.distance_m = distance_m_;
  out.poses = s.poses;
  return out;
}

ModelMesh Engine::Impl::model() const {
  constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
  ModelMesh m;
  std::vector<std::uint32_t> remap;
  for (const Scan& s : session_.scans()) {
    const PointBuffer& p = s.points;
    remap.assign(p.size(), unused);
    const auto& t = s.triangles;
    const Eigen::Matrix3f R = s.T_world_scan.rotation().cast<float>();
    const Eigen::Vector3f o = s.T_world_scan.translation().cast<float>();
    auto vertex = [&](std::uint32_t i) {
      if (remap[i] == unused) {
        remap[i] = static_cast<std::uint32_t>(m.x.size());
        const Eigen::Vector3f w = R * Eigen::Vector3f(p.x[i], p.y[i], p.z[i]) + o;
        const Eigen::Vector3f n = R * Eigen::Vector3f(p.nx[i], p.ny[i], p.nz[i]);
        m.x.push_back(w.x()), m.y.push_back(w.y()), m.z.push_back(w.z());
        m.nx.push_back(n.x()), m.ny.push_back(n.y()), m.nz.push_back(n.z());
        m.quality.push_back(p.quality[i]);
        m.scan.push_back(s.id);
      }
      return remap[i];
    };
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!t.kept[k]) continue;
      m.faces.push_back({vertex(t.a[k]), vertex(t.b[k]), vertex(t.c[k])});
    }
  }
  return m;
}

GridMap Engine::Impl::map_of(bool navigation) const {
  const planning::CellsView g = session_.grid().view();
  const GridGeometry& geo = g.geometry;
  GridMap m{geo.origin_x, geo.origin_y, geo.cell_m, geo.cols, geo.rows, {}};
  m.value.assign(geo.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t c = 0; c < geo.size(); ++c)
    if (g.explored(c)) m.value[c] = navigation ? g.nav[c] : g.mean_quality(c);
  return m;
}

GridMap Engine::Impl::navigation_map() const { return map_of(true); }
GridMap Engine::Impl::quality_map() const { return map_of(false); }

RunRecord Engine::Impl::record(const std::string& world) const {
  RunRecord run = run_;
  const Config& config = session_.config();
  run.world = world;
  run.planner = to_string(config.planner.kind);
  run.seed = config.seed;
  const planning::UtilityParams& w = config.planner.utility;
  run.weights = {w.w_A, w.w_Q, w.w_O, w.w_C};
  run.config_toml = settings_.toml();
  const SessionState final_state = session_.state();
  run.distance_m = distance_m_;
  run.coverage = final_state.coverage;
  run.quality = final_state.quality;
  // Poses may have moved since each record was made (loop closure): report the final ones.
  for (auto& rec : run.scans) rec.T_world_scan = final_state.poses[rec.index];
  run.wall_s = elapsed_s();
  return run;
}

const ScanRecord& Engine::Impl::latest_scan() const {
  if (run_.scans.empty()) throw std::logic_error("Engine::latest_scan: no scan ingested yet");
  return run_.scans.back();
}

Engine::Engine(const Settings& settings, ExplorationArea area, Clock clock, const EmbreeDevice* device)
    : impl_(std::make_unique<Impl>(settings, std::move(area), std::move(clock),
                                   device != nullptr ? device->get() : nullptr)) {}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

IngestSummary Engine::ingest(const RawScan& raw, const PosePrior& prior, double acquisition_s) {
  return impl_->ingest(raw, prior, acquisition_s);
}
NextView Engine::plan() { return impl_->plan(); }
void Engine::report_drive(const NextView& view, const DriveOutcome& outcome, double drive_s) {
  impl_->report_drive(view, outcome, drive_s);
}
EngineState Engine::state() const { return impl_->state(); }
ModelMesh Engine::model() const { return impl_->model(); }
GridMap Engine::navigation_map() const { return impl_->navigation_map(); }
GridMap Engine::quality_map() const { return impl_->quality_map(); }
RunRecord Engine::record(const std::string& world) const { return impl_->record(world); }
const ScanRecord& Engine::latest_scan() const { return impl_->latest_scan(); }
const Settings& Engine::settings() const { return impl_->settings(); }

}  // namespace vantage
