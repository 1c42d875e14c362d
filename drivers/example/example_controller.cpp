// An example controller: the program a robot integrator starts from. It
// implements the three driver interfaces (here each forwards to the
// simulated robot; on a robot they talk to the laser, the turret and the
// base), keeps the crash-safe session log, and runs a whole exploration
// through the public interface alone, then writes the outputs.
//
//   example_controller --world simple --seed 3 --out DIR [--max-scans N] [--threads N]
#include <vantage/outputs.hpp>
#include <vantage/session_log.hpp>
#include <vantage/simulated_robot.hpp>
#include <vantage/vantage.hpp>

#include <tbb/task_arena.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

// The laser: one stop-and-scan view per call, the turret spun through its sweep.
class ExampleLaser final : public vantage::Laser {
 public:
  explicit ExampleLaser(vantage::Laser& device) : device_(device) {}
  vantage::FanGeometry fan() const override { return device_.fan(); }
  vantage::RawScan acquire_sweep(vantage::Turret& turret, std::uint64_t sequence) override {
    return device_.acquire_sweep(turret, sequence);
  }

 private:
  vantage::Laser& device_;
};

class ExampleTurret final : public vantage::Turret {
 public:
  explicit ExampleTurret(vantage::Turret& device) : device_(device) {}
  std::vector<double> sweep_angles() const override { return device_.sweep_angles(); }
  double angle_rad() const override { return device_.angle_rad(); }
  void move_to(double psi_rad) override { device_.move_to(psi_rad); }

 private:
  vantage::Turret& device_;
};

// The base: the localization prior at a stop, and driving a path.
class ExampleBase final : public vantage::Base {
 public:
  explicit ExampleBase(vantage::Base& device) : device_(device) {}
  vantage::PosePrior pose_prior() const override { return device_.pose_prior(); }
  vantage::DriveOutcome follow(std::span<const Eigen::Vector2d> waypoints) override {
    return device_.follow(waypoints);
  }

 private:
  vantage::Base& device_;
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

int run(const std::string& world, std::int64_t seed, std::int64_t max_scans, const std::filesystem::path& out) {
  vantage::Settings settings;  // or vantage::Settings::from_file("robot.toml")
  settings.set("run.seed", seed);
  if (max_scans > 0) settings.set("stop.max_scans", max_scans);

  const vantage::EmbreeDevice device;  // one for the simulated world and the engine
  vantage::SimulatedRobot robot(world, settings, &device);
  ExampleLaser laser(robot.laser());
  ExampleTurret turret(robot.turret());
  ExampleBase base(robot.base());

  vantage::Engine engine(settings, robot.area(), now_s, &device);
  std::filesystem::create_directories(out);
  std::filesystem::remove(out / "session.vlog");
  auto log = vantage::io::SessionLogWriter::create(out / "session.vlog", settings.toml());

  for (std::uint64_t stop = 0;; ++stop) {
    const vantage::PosePrior prior = base.pose_prior();
    const vantage::RawScan scan = laser.acquire_sweep(turret, stop);
    log.append_scan(scan, prior);  // on disk before the engine sees it
    const vantage::IngestSummary ingested = engine.ingest(scan, prior);
    const vantage::NextView next = engine.plan();
    std::printf("scan %u: coverage %.1f %%\n", ingested.scan_id, 100.0 * ingested.coverage);
    if (next.stop != vantage::StopReason::none) {
      std::printf("stopped by %s\n", vantage::to_string(next.stop));
      break;
    }
    const vantage::DriveOutcome moved = base.follow(next.path);
    log.append_drive({ingested.scan_id, {next.path, moved}});
    engine.report_drive(next, moved);
  }
  vantage::write_outputs(out, engine, {world, true});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world = "simple";
  std::int64_t seed = 1, max_scans = 0, threads = 0;
  std::filesystem::path out;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--world")
      world = value;
    else if (flag == "--seed")
      seed = std::atoll(value.c_str());
    else if (flag == "--max-scans")
      max_scans = std::atoll(value.c_str());
    else if (flag == "--threads")
      threads = std::atoll(value.c_str());
    else if (flag == "--out")
      out = value;
    else {
      std::fprintf(stderr, "example_controller: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "example_controller: --out DIR is required\n");
    return 2;
  }
  try {
    // The host owns the threads: the engine works in the arena it is called in.
    tbb::task_arena arena(threads > 0 ? static_cast<int>(threads) : tbb::task_arena::automatic);
    int code = 0;
    arena.execute([&] { code = run(world, seed, max_scans, out); });
    return code;
  } catch (const vantage::ConfigError& e) {
    std::fprintf(stderr, "example_controller: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_controller: %s\n", e.what());
    return 1;
  }
}
