// vantage scan: one simulated stop-and-scan view. The base is put on the
// ground at --pose, the LMS-111 on its turret sweeps, and the returns are
// written as PLY points in the world frame (x y z range row col label), the
// true sensor pose and the fan layout as comments.
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/world_args.hpp"
#include "engine/cli/command.hpp"
#include "engine/model/scan.hpp"
#include "io/ply/ply.hpp"

namespace vantage::cli {
namespace {

constexpr double rad_to_deg = 180.0 / std::numbers::pi;

struct ScanOptions {
  std::string world = "simple";
  std::uint64_t seed = 1;
  std::string pose, area, start, out;
  std::string step = "0.5";
  bool full_turn = false;
  bool ascii = false;
};

io::PlyMesh scan_points(const RawScan& raw, const Eigen::Isometry3d& T_world_sensor, const std::string& world,
                        const ScanOptions& o, const sim::PlanarPose& pose) {
  const Scan scan = scan_from_raw(raw, 0, PosePrior{});
  const PointBuffer& p = scan.points;
  std::vector<float> x, y, z, range;
  std::vector<std::uint16_t> row, col, label;
  for (std::uint32_t r = 0; r < p.rows; ++r)
    for (std::uint32_t c = 0; c < p.cols; ++c) {
      const std::size_t i = std::size_t(r) * p.cols + c;
      if (!is_valid(p.flags[i])) continue;
      const Eigen::Vector3d w = T_world_sensor * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
      x.push_back(static_cast<float>(w.x()));
      y.push_back(static_cast<float>(w.y()));
      z.push_back(static_cast<float>(w.z()));
      range.push_back(p.range[i]);
      row.push_back(static_cast<std::uint16_t>(r));
      col.push_back(static_cast<std::uint16_t>(c));
      label.push_back(p.label.empty() ? 0 : p.label[i]);
    }
  io::PlyMesh ply;
  ply.vertex = {{"x", std::move(x)},         {"y", std::move(y)},     {"z", std::move(z)},
                {"range", std::move(range)}, {"row", std::move(row)}, {"col", std::move(col)},
                {"label", std::move(label)}};
  std::ostringstream c1, c2, c3;
  c1.precision(12);
  c1 << "T_world_sensor";  // row-major 3 x 4
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) c1 << " " << T_world_sensor.matrix()(i, j);
  c2 << "pose x " << pose.x << " y " << pose.y << " yaw_deg " << pose.yaw_rad * rad_to_deg;
  c3 << "fan rows " << raw.fan.rows << " cols " << raw.fan.cols << " first_beam_deg "
     << raw.fan.first_beam_rad * rad_to_deg << " beam_step_deg " << raw.fan.beam_step_rad * rad_to_deg
     << " turret_step_deg " << o.step << (o.full_turn ? " full_turn" : " half_turn") << " range_m "
     << raw.fan.min_range_m << " " << raw.fan.max_range_m;
  ply.comments = {"vantage scan of world " + world + " seed " + std::to_string(o.seed) +
                      ": points in the world frame (x east, y north, z up), metres",
                  c1.str(), c2.str(), c3.str()};
  return ply;
}

}  // namespace

static const RegisterCommand register_scan{
    "scan", [](CLI::App& app) {
      auto o = std::make_shared<ScanOptions>();
      auto* cmd = app.add_subcommand("scan", "Simulate one stop-and-scan view and write its points as PLY");
      cmd->add_option("--world", o->world, "simple | structured | cluttered | FILE.obj | FILE.ply")
          ->capture_default_str();
      cmd->add_option("--pose", o->pose, "base pose X,Y,YAW on the ground (metres, degrees)")->required();
      cmd->add_option("--seed", o->seed, "seed of the world and of the range noise")
          ->capture_default_str()
          ->check(seed_validator);
      cmd->add_option("--step", o->step, "angular step of beams and turret, degrees: 0.5 or 0.25")
          ->capture_default_str();
      cmd->add_flag("--full-turn", o->full_turn, "turn the turret 360 degrees instead of 180");
      cmd->add_option("--area", o->area, "exploration area override (mesh worlds)");
      cmd->add_option("--start", o->start, "start pose override X,Y[,YAW]");
      cmd->add_option("--out", o->out, "output PLY file")->required();
      cmd->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary little-endian");
      return [o]() -> int {
        std::optional<sim::World> world;
        std::optional<sim::SimBase> base;
        sim::PlanarPose pose;
        sim::LaserParams laser;
        sim::TurretParams turret;
        try {
          if (o->step != "0.5" && o->step != "0.25")
            throw std::invalid_argument("--step '" + o->step + "': expected 0.5 or 0.25");
          laser.beam_step_deg = turret.step_deg = std::stod(o->step);
          turret.sweep_deg = o->full_turn ? 360.0 : 180.0;
          pose = sim::parse_planar_pose(o->pose, "--pose", true);
          world.emplace(sim::open_world(o->world, o->seed, o->area, o->start));
          base.emplace(*world, sim::BaseParams{}, o->seed);
          base->place(pose.x, pose.y, pose.yaw_rad);
        } catch (const std::invalid_argument& e) {
          std::cerr << "vantage scan: " << e.what() << "\n";
          return exit_bad_input;
        }
        sim::SimLaser lms(*world, laser, o->seed);
        sim::SimTurret spin(turret);
        lms.set_pose(base->T_world_sensor());
        const RawScan raw = lms.acquire_sweep(spin, 0);
        const io::PlyMesh ply = scan_points(raw, base->T_world_sensor(), world->name(), *o, pose);
        io::write_ply(o->out, ply, o->ascii ? io::PlyFormat::ascii : io::PlyFormat::binary_little_endian);
        const Eigen::Vector3d s = base->T_world_sensor().translation();
        std::cout << "scan of " << world->name() << ": " << ply.vertex_count() << " points of " << raw.range_m.size()
                  << " beams from sensor at (" << s.x() << ", " << s.y() << ", " << s.z() << ") -> " << o->out << "\n";
        return exit_ok;
      };
    }};

}  // namespace vantage::cli
