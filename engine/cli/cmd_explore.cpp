// vantage explore: the main job. Builds the configuration (defaults, then
// --config FILE.toml, then the flags), a simulated robot in --world, and runs
// the exploration loop; writes the model, maps and reports into --out.
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "drivers/sim/world_args.hpp"
#include "engine/cli/command.hpp"
#include "engine/cli/explore_run.hpp"
#include "engine/explore/explore.hpp"
#include "engine/simulation/sim_rig.hpp"
#include "io/core/files.hpp"
#include "io/maps/map_figure.hpp"
#include "io/maps/png.hpp"
#include "io/maps/ros_map.hpp"
#include "io/ply/ply.hpp"
#include "io/report/report.hpp"
#include "io/session_log/session_log.hpp"
#include "kernels/core/random.hpp"

namespace vantage::cli {

namespace fs = std::filesystem;

RunConfig build_config(const ExploreOptions& o) {
  RunConfig c;
  derive(c);
  if (!o.config_file.empty()) c = parse_run_config(io::read_text_file(o.config_file), o.config_file);
  KeyTable keys = run_config_keys(c);
  if (!o.planner.empty()) {
    const std::string problem = keys.find("planner", "kind")->set(o.planner);
    if (!problem.empty()) throw ConfigError("--planner: key planner.kind" + problem);
  }
  if (!o.weights.empty()) set_weights(c.engine, o.weights, "--weights");
  if (o.seed) c.engine.seed = *o.seed;
  if (o.max_scans) {
    c.engine.stop.max_scans = *o.max_scans;
    validate(c, "--max-scans");
  }
  derive(c);
  return c;
}

namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// The merged, registered mesh: every valid point that a kept triangle uses,
// in the world frame, with its normal, quality AP and scan id.
io::PlyMesh merged_model(const Session& session) {
  constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
  std::vector<float> x, y, z, nx, ny, nz, quality;
  std::vector<std::uint32_t> scan_id;
  io::PlyMesh mesh;
  std::vector<std::uint32_t> remap;
  for (const Scan& s : session.scans()) {
    const PointBuffer& p = s.points;
    remap.assign(p.size(), unused);
    const auto& t = s.triangles;
    const Eigen::Matrix3f R = s.T_world_scan.rotation().cast<float>();
    const Eigen::Vector3f o = s.T_world_scan.translation().cast<float>();
    auto vertex = [&](std::uint32_t i) {
      if (remap[i] == unused) {
        remap[i] = static_cast<std::uint32_t>(x.size());
        const Eigen::Vector3f w = R * Eigen::Vector3f(p.x[i], p.y[i], p.z[i]) + o;
        const Eigen::Vector3f n = R * Eigen::Vector3f(p.nx[i], p.ny[i], p.nz[i]);
        x.push_back(w.x()), y.push_back(w.y()), z.push_back(w.z());
        nx.push_back(n.x()), ny.push_back(n.y()), nz.push_back(n.z());
        quality.push_back(p.quality[i]);
        scan_id.push_back(s.id);
      }
      return remap[i];
    };
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!t.kept[k]) continue;
      mesh.faces.push_back({vertex(t.a[k]), vertex(t.b[k]), vertex(t.c[k])});
    }
  }
  mesh.comments.push_back("vantage merged model: world frame (x east, y north, z up), metres");
  mesh.vertex = {{"x", x},         {"y", y}, {"z", z}, {"nx", nx}, {"ny", ny}, {"nz", nz}, {"quality", quality},
                 {"scan", scan_id}};
  return mesh;
}

// navmap.pgm + navmap.yaml (ROS map_server; occupancy = 1 - C_nc, unknown
// cells unknown), navmap.png and quality.png (mean AP per cell, colder =
// better) with the driven path and the numbered scan positions.
void write_maps(const fs::path& out, const Session& session, const RunRecord& run) {
  const planning::CellsView g = session.grid().view();
  const GridGeometry& geo = g.geometry;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  io::OccupancyGrid occ;
  occ.geometry = geo;
  occ.occupancy.assign(geo.size(), nan);
  std::vector<float> nav(geo.size(), nan), quality(geo.size(), nan);
  for (std::uint32_t c = 0; c < geo.size(); ++c) {
    if (!g.explored(c)) continue;
    nav[c] = g.nav[c];
    occ.occupancy[c] = 1.0f - g.nav[c];
    quality[c] = g.mean_quality(c);
  }
  io::write_ros_map(out / "navmap", occ);
  std::vector<std::array<double, 2>> path, scans;
  for (const auto& r : run.scans) {
    const Eigen::Vector3d t = r.T_world_scan.translation();
    scans.push_back({t.x(), t.y()});
    path.insert(path.end(), r.plan.path.begin(), r.plan.path.end());
  }
  if (!run.scans.empty() && run.scans.back().plan.found) {
    // the last plan was never driven
    path.resize(path.size() - run.scans.back().plan.path.size());
  }
  io::MapFigureStyle style;
  style.first_number = 0;  // scan numbers as in the reports
  io::write_png(out / "navmap.png", io::map_figure(nav, geo, path, scans, style));
  io::write_png(out / "quality.png", io::map_figure(quality, geo, path, scans, style));
}

std::string progress_line(const ScanRecord& r) {
  std::ostringstream o;
  const StageTimes& t = r.time;
  o << "scan " << r.index << ": coverage " << fixed(100.0 * r.coverage, 1) << " %, quality " << fixed(r.quality, 4)
    << ", distance " << fixed(r.distance_m, 1) << " m";
  if (r.plan.found) o << ", next u " << fixed(r.plan.utility, 4);
  if (r.driven && !r.drive.reached) o << ", base " << r.drive.why_stopped << " (target refused)";
  o << " | scan " << fixed(t.scan_s, 2) << " s, mesh " << fixed(t.mesh_s, 3) << " s, register "
    << fixed(t.register_s, 3) << " s, analyse " << fixed(t.analyse_s, 3) << " s, project " << fixed(t.project_s, 3)
    << " s, plan " << fixed(t.plan_s, 3) << " s, drive " << fixed(t.drive_s, 2) << " s";
  return o.str();
}

}  // namespace

namespace {

// The stops of a crashed run, read back from its session log, with the
// configuration it ran with.
struct ResumeLog {
  RunConfig config;
  std::vector<LoggedStop> stops;
};

ResumeLog read_resume_log(const fs::path& log_path) {
  if (!fs::exists(log_path)) throw std::invalid_argument("--resume: " + log_path.string() + ": no such file");
  ResumeLog r;
  io::replay_session_log(
      log_path, [&](const std::string& toml) { r.config = parse_run_config(toml, log_path.string()); },
      [&](const RawScan& raw, const PosePrior& prior) {
        r.stops.push_back(LoggedStop{raw, prior, {}});
      },
      [&](const io::LoggedDrive& d) { r.stops.back().drive = d.drive; });
  return r;
}

// A crashed run's robot lost its state with the process; the simulator is
// deterministic, so it is brought back by driving the logged paths again.
// Its first scan from the start must be the logged one: otherwise the log
// was made in another world (the log does not name it).
void catch_up(SimRig& rig, const std::vector<LoggedStop>& stops, const std::string& world, std::uint64_t seed,
              const fs::path& log) {
  sim::SimTurret turret = rig.turret;
  if (!stops.empty() && rig.laser.acquire_sweep(turret, 0).range_m != stops.front().raw.range_m)
    throw std::invalid_argument("--resume: " + log.string() + " was not recorded in world " + world + " with seed " +
                                std::to_string(seed) + " (its first scan differs; give the run's --world)");
  for (std::size_t k = 0; k < stops.size(); ++k) {
    if (!stops[k].drive) continue;
    const DriveOutcome again = rig.base.follow(stops[k].drive->waypoints);
    const DriveOutcome& logged = stops[k].drive->outcome;
    if (again.distance_m != logged.distance_m || again.reached != logged.reached)
      throw std::invalid_argument("--resume: " + log.string() +
                                  ": the simulator does not repeat the drive after scan " + std::to_string(k));
  }
}

// One simulated run into o.out; `replay` holds the stops of a crashed run
// whose log in o.out is continued.
RunRecord run_in_sim(const RunConfig& config, const ExploreOptions& o, const std::vector<LoggedStop>& replay) {
  const sim::World world = sim::open_world(o.world, config.engine.seed, "", "");
  SimRig rig(world, config);
  Session session(config.engine, world.area(), now_s);
  const std::string config_toml = to_toml(config);

  const fs::path log_path = o.out / "session.vlog";
  std::optional<io::SessionLogWriter> log;
  if (o.resume.empty()) {
    fs::create_directories(o.out);
    if (fs::exists(log_path)) fs::remove(log_path);  // a new run replaces the old one's log
    log.emplace(io::SessionLogWriter::create(log_path, config_toml));
  } else {
    catch_up(rig, replay, o.world, config.engine.seed, log_path);
    log.emplace(io::SessionLogWriter::resume(log_path));  // cuts a torn last record off
  }

  ExploreHooks hooks;
  hooks.clock = now_s;
  hooks.before_ingest = [&](const RawScan& raw, const PosePrior& prior) { log->append_scan(raw, prior); };
  hooks.after_drive = [&](std::uint32_t scan, const DrivenPath& drive) {
    log->append_drive(io::LoggedDrive{scan, drive});
  };
  hooks.after_scan = [&](const ScanRecord& r, const SessionState&) {
    if (o.progress) std::cout << progress_line(r) << std::endl;
  };
  RunRecord run = explore(session, Robot{rig.laser, rig.turret, rig.base}, hooks, replay);
  run.world = o.world;
  run.config_toml = config_toml;

  if (o.write_model) io::write_ply(o.out / "model.ply", merged_model(session));
  write_maps(o.out, session, run);
  io::write_reports(o.out, run);
  return run;
}

}  // namespace

// One simulated exploration with outputs in `out` (created if missing).
// Throws ConfigError / std::invalid_argument for bad input before anything is written.
RunRecord run_simulated(const RunConfig& config, const ExploreOptions& o) {
  ExploreOptions fresh = o;
  fresh.resume.clear();
  return run_in_sim(config, fresh, {});
}

RunRecord resume_simulated(const ExploreOptions& o) {
  const ResumeLog r = read_resume_log(o.resume / "session.vlog");
  ExploreOptions here = o;
  here.out = o.resume;
  return run_in_sim(r.config, here, r.stops);
}

namespace {

const RegisterCommand explore_command{
    "explore", [](CLI::App& app) {
      auto* cmd = app.add_subcommand(
          "explore", "explore a world autonomously (next-best-view) and write the model, maps and reports");
      auto o = std::make_shared<ExploreOptions>();
      auto print_config = std::make_shared<bool>(false);
      cmd->add_option("--world", o->world, "simple | structured | cluttered | a mesh file (.obj, .ply)");
      cmd->add_option("--planner", o->planner, "nbv | greedy | frontier (default: planner.kind of the configuration)");
      cmd->add_option("--weights", o->weights, "w_A,w_Q,w_O,w_C of (1), e.g. 0.65,0.25,0.10,0.09");
      cmd->add_option("--config", o->config_file,
                      "TOML configuration (see engine/config/defaults.toml, docs/configuration.md)");
      cmd->add_option("--seed", o->seed, "seed of the world, the sensor noise and the planner");
      cmd->add_option("--max-scans", o->max_scans, "scan budget (stop.max_scans)");
      cmd->add_option("--out", o->out, "output folder");
      cmd->add_option("--threads", o->threads, "worker threads (0: all cores)");
      cmd->add_option(
          "--resume", o->resume,
          "continue the crashed run in DIR from its session log (configuration from the log; give its --world)");
      cmd->add_flag(
          "--no-model", [o](std::int64_t) { o->write_model = false; }, "skip model.ply");
      cmd->add_flag(
          "--quiet", [o](std::int64_t) { o->progress = false; }, "no progress lines");
      cmd->add_flag("--print-config", *print_config, "print the effective configuration as TOML and exit");
      return [o, print_config]() -> int {
        if (!o->resume.empty() && (!o->out.empty() || !o->planner.empty() || !o->weights.empty() ||
                                   !o->config_file.empty() || o->seed || o->max_scans || *print_config)) {
          std::cerr
              << "vantage explore: --resume DIR takes the configuration from DIR's session log and writes into DIR; "
                 "give only --world, --threads, --quiet, --no-model with it\n";
          return exit_bad_input;
        }
        RunConfig config;
        try {
          config = build_config(*o);
        } catch (const std::exception& e) {
          std::cerr << "vantage explore: " << e.what() << "\n";
          return exit_bad_input;
        }
        if (*print_config) {
          std::cout << to_toml(config);
          return exit_ok;
        }
        if (o->out.empty() && o->resume.empty()) {
          std::cerr << "vantage explore: --out DIR is required\n";
          return exit_bad_input;
        }
        std::optional<tbb::global_control> threads;
        if (o->threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, o->threads);
        try {
          const RunRecord run = o->resume.empty() ? run_simulated(config, *o) : resume_simulated(*o);
          std::cout << "explore: " << run.scans.size() << " scans, coverage " << fixed(100.0 * run.coverage, 1)
                    << " %, quality " << fixed(run.quality, 4) << ", distance " << fixed(run.distance_m, 1)
                    << " m, stopped by " << to_string(run.stop_reason) << "; outputs in "
                    << (o->resume.empty() ? o->out : o->resume).string() << "\n";
        } catch (const ConfigError& e) {
          std::cerr << "vantage explore: " << e.what() << "\n";
          return exit_bad_input;
        } catch (const std::invalid_argument& e) {
          std::cerr << "vantage explore: " << e.what() << "\n";
          return exit_bad_input;
        } catch (const io::SessionLogError& e) {
          std::cerr << "vantage explore: " << e.what() << "\n";
          return exit_bad_input;
        }
        return exit_ok;
      };
    }};

}  // namespace
}  // namespace vantage::cli
