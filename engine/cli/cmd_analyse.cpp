// vantage analyse: one scan through the analysis stage (paper 3.1.1, 3.2,
// 3.3.1) written as a PLY mesh: faces = kept triangles, per-vertex x y z and
// nx ny nz in the world frame, ground (F), obstacle (B), quality (AP), area
// (P_Ar), so CloudCompare or MeshLab can colour by any of them. The scan is a
// simulated stop (--world, --pose) or a real 3DTK uos file (--scan FILE.3d).
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "drivers/sim/world_args.hpp"
#include "engine/analysis/analyse_scan.hpp"
#include "engine/cli/command.hpp"
#include "io/ply/ply.hpp"
#include "io/uos/uos.hpp"

namespace vantage::cli {
namespace {

struct AnalyseOptions {
  std::string world = "simple";
  std::uint64_t seed = 1;
  std::string pose, scan, out, robot_up;
  std::string ground_plane = "auto";
  std::string step = "0.5";
  bool full_turn = false;
  bool ascii = false;
  double sensor_height_m = 1.0;
  double gamma_min = analysis::TriangulateParams{}.gamma_min;
  double gamma_max = analysis::TriangulateParams{}.gamma_max;
};

// The mesh of an analysed scan: valid points only, faces re-indexed.
io::PlyMesh analysed_mesh(const Scan& scan, const std::string& source) {
  const PointBuffer& p = scan.points;
  const Eigen::Isometry3d& T = scan.T_world_scan;
  std::vector<std::uint32_t> vertex_of(p.size(), analysis::no_triangle);
  std::vector<float> x, y, z, nx, ny, nz, ground, obstacle, quality, area;
  std::vector<std::uint16_t> label;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    vertex_of[i] = static_cast<std::uint32_t>(x.size());
    const Eigen::Vector3d w = T * Eigen::Vector3d(p.x[i], p.y[i], p.z[i]);
    const Eigen::Vector3d n = T.linear() * Eigen::Vector3d(p.nx[i], p.ny[i], p.nz[i]);
    x.push_back(static_cast<float>(w.x()));
    y.push_back(static_cast<float>(w.y()));
    z.push_back(static_cast<float>(w.z()));
    nx.push_back(static_cast<float>(n.x()));
    ny.push_back(static_cast<float>(n.y()));
    nz.push_back(static_cast<float>(n.z()));
    ground.push_back(p.ground[i]);
    obstacle.push_back(p.obstacle[i]);
    quality.push_back(p.quality[i]);
    area.push_back(p.area[i]);
    if (!p.label.empty()) label.push_back(p.label[i]);
  }
  io::PlyMesh ply;
  const auto& t = scan.triangles;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t.kept[k]) ply.faces.push_back({vertex_of[t.a[k]], vertex_of[t.b[k]], vertex_of[t.c[k]]});
  ply.vertex = {{"x", std::move(x)},
                {"y", std::move(y)},
                {"z", std::move(z)},
                {"nx", std::move(nx)},
                {"ny", std::move(ny)},
                {"nz", std::move(nz)},
                {"ground", std::move(ground)},
                {"obstacle", std::move(obstacle)},
                {"quality", std::move(quality)},
                {"area", std::move(area)}};
  if (!label.empty()) ply.vertex.push_back({"label", std::move(label)});
  std::ostringstream pose;
  pose.precision(12);
  pose << "T_world_scan";  // row-major 3 x 4
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) pose << " " << T.matrix()(i, j);
  ply.comments = {"vantage analyse of " + source +
                      ": world frame, metres; ground = F (4), obstacle = B (7),"
                      " quality = AP (10), area = P_Ar (8) m^2",
                  pose.str(),
                  "triangles " + std::to_string(t.size()) + " kept " + std::to_string(ply.faces.size()) +
                      " interest_zones " + std::to_string(scan.interest_zones.size())};
  return ply;
}

}  // namespace

static const RegisterCommand register_analyse{
    "analyse", [](CLI::App& app) {
      auto o = std::make_shared<AnalyseOptions>();
      auto* cmd =
          app.add_subcommand("analyse", "Analyse one scan (mesh, F, B, AP, interest zones) and write the mesh as PLY");
      auto* world_opt = cmd->add_option("--world", o->world, "simple | structured | cluttered | FILE.obj | FILE.ply")
                            ->capture_default_str();
      auto* pose_opt =
          cmd->add_option("--pose", o->pose, "simulated base pose X,Y,YAW on the ground (metres, degrees)");
      auto* scan_opt =
          cmd->add_option("--scan", o->scan, "a real 3DTK uos scan FILE.3d (with .pose / .frames beside it)");
      pose_opt->excludes(scan_opt);
      scan_opt->excludes(pose_opt);
      scan_opt->excludes(world_opt);
      cmd->add_option("--seed", o->seed, "seed of the world and of the range noise")
          ->capture_default_str()
          ->check(seed_validator);
      cmd->add_option("--step", o->step, "simulated angular step, degrees: 0.5 or 0.25")->capture_default_str();
      cmd->add_flag("--full-turn", o->full_turn, "turn the simulated turret 360 degrees instead of 180");
      cmd->add_option("--sensor-height", o->sensor_height_m, "sensor height above the ground under the robot, m")
          ->capture_default_str();
      cmd->add_option("--robot-up", o->robot_up, "the base's up axis in the sensor frame X,Y,Z (mount calibration)");
      cmd->add_option("--ground-plane", o->ground_plane,
                      "ground under the robot: mount (--robot-up, --sensor-height), estimate (plane through the "
                      "lowest near-field returns), auto (estimate for --scan, mount when simulated)")
          ->capture_default_str();
      cmd->add_option("--gamma-min", o->gamma_min, "shape test: keep triangles with gamma >= this")
          ->capture_default_str();
      cmd->add_option("--gamma-max", o->gamma_max, "shape test: keep triangles with gamma <= this")
          ->capture_default_str();
      cmd->add_option("--out", o->out, "output PLY mesh")->required();
      cmd->add_flag("--ascii", o->ascii, "write ASCII PLY instead of binary little-endian");
      return [o]() -> int {
        Scan scan;
        std::string source;
        AnalysisParams cfg;
        try {
          if (o->pose.empty() == o->scan.empty())
            throw std::invalid_argument("give either --pose (simulated) or --scan FILE.3d");
          if (!(o->sensor_height_m >= 0.0 && o->sensor_height_m < 10.0))
            throw std::invalid_argument("--sensor-height " + std::to_string(o->sensor_height_m) + ": expected 0-10 m");
          if (!(o->gamma_min >= 0.0 && o->gamma_max > o->gamma_min))
            throw std::invalid_argument("--gamma-min " + std::to_string(o->gamma_min) + " / --gamma-max " +
                                        std::to_string(o->gamma_max) + ": expected 0 <= min < max");
          cfg.sensor_height_m = o->sensor_height_m;
          cfg.mesh.gamma_min = o->gamma_min;
          cfg.mesh.gamma_max = o->gamma_max;
          if (!o->robot_up.empty()) {
            const std::vector<double> up = sim::parse_numbers(o->robot_up, "--robot-up");
            const double squared = up.size() == 3 ? up[0] * up[0] + up[1] * up[1] + up[2] * up[2] : 0.0;
            if (!(squared > 1e-12) || !std::isfinite(squared))
              throw std::invalid_argument("--robot-up '" + o->robot_up +
                                          "': expected a non-zero X,Y,Z of moderate size");
            for (int k = 0; k < 3; ++k) cfg.robot_up[k] = up[static_cast<std::size_t>(k)];
          }
          if (o->ground_plane != "auto" && o->ground_plane != "mount" && o->ground_plane != "estimate")
            throw std::invalid_argument("--ground-plane '" + o->ground_plane + "': expected auto, mount or estimate");
          cfg.estimate_ground_plane =
              o->ground_plane == "estimate" || (o->ground_plane == "auto" && !o->scan.empty() && o->robot_up.empty());
          if (!o->scan.empty()) {
            scan = std::move(io::read_uos_scan(o->scan).scan);
            source = o->scan;
          } else {
            if (o->step != "0.5" && o->step != "0.25")
              throw std::invalid_argument("--step '" + o->step + "': expected 0.5 or 0.25");
            sim::LaserParams laser;
            sim::TurretParams turret;
            laser.beam_step_deg = turret.step_deg = std::stod(o->step);
            turret.sweep_deg = o->full_turn ? 360.0 : 180.0;
            const sim::PlanarPose at = sim::parse_planar_pose(o->pose, "--pose", true);
            const sim::World w = sim::open_world(o->world, o->seed, "", "");
            sim::SimBase base(w, sim::BaseParams{}, o->seed);
            base.place(at.x, at.y, at.yaw_rad);
            cfg.sensor_height_m = base.params().sensor_height_m;
            sim::SimLaser lms(w, laser, o->seed);
            sim::SimTurret spin(turret);
            lms.set_pose(base.T_world_sensor());
            PosePrior prior;
            prior.T_world_sensor = base.T_world_sensor();
            scan = scan_from_raw(lms.acquire_sweep(spin, 0), 0, prior);
            source = "world " + w.name() + " seed " + std::to_string(o->seed) + " pose " + o->pose;
          }
        } catch (const std::invalid_argument& e) {
          std::cerr << "vantage analyse: " << e.what() << "\n";
          return exit_bad_input;
        } catch (const io::UosError& e) {
          std::cerr << "vantage analyse: " << e.what() << "\n";
          return exit_bad_input;
        }
        analyse_scan(scan, cfg);
        const io::PlyMesh ply = analysed_mesh(scan, source);
        io::write_ply(o->out, ply, o->ascii ? io::PlyFormat::ascii : io::PlyFormat::binary_little_endian);
        std::size_t ground = 0, obstacle = 0;
        for (float f : ply.column<float>("ground")) ground += f >= 0.65f ? 1 : 0;
        for (float b : ply.column<float>("obstacle")) obstacle += b >= 0.83f ? 1 : 0;
        std::cout << "analysed " << source << ": " << ply.vertex_count() << " points, " << ply.faces.size()
                  << " kept triangles, " << scan.interest_zones.size() << " interest zones, " << ground
                  << " ground (F >= 0.65), " << obstacle << " obstacle (B >= 0.83) -> " << o->out << "\n";
        return exit_ok;
      };
    }};

}  // namespace vantage::cli
