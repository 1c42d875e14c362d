// vantage register SRC TARGET: one point-to-plane ICP (kernels/slam/icp.hpp)
// of a source cloud against a target cloud, from the identity or --init.
// Reads PCD, legacy VTK, CSV and 3DTK uos (.3d) by extension. Prints
// T_target_source, fitness, RMSE, iterations and the time taken.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/cli/command.hpp"
#include "io/pcd/pcd.hpp"
#include "io/uos/uos.hpp"
#include "io/vtk/csv_cloud.hpp"
#include "io/vtk/vtk.hpp"
#include "kernels/core/world_extent.hpp"
#include "kernels/slam/icp.hpp"

namespace vantage::cli {
namespace {

PointCloud read_cloud(const std::string& path) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext == ".pcd") return io::read_pcd(path).points;
  if (ext == ".vtk") return io::read_vtk_points(path);
  if (ext == ".csv") return io::read_csv_cloud(path);
  if (path.size() >= 3 && path.substr(path.size() - 3) == ".3d") {
    io::UosOptions o;
    o.require_pose = false;
    const PointBuffer p = io::read_uos_points(path, o);
    PointCloud c;  // the returns only: missing and too-close readings are flagged, not points
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.flags[i] == point_flag::valid) c.push_back(p.x[i], p.y[i], p.z[i]);
    return c;
  }
  throw std::invalid_argument(path + ": unknown cloud format (expected .pcd, .vtk, .csv or .3d)");
}

// "x,y,z,roll,pitch,yaw" in metres and degrees.
Eigen::Isometry3d parse_init(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    double d = 0.0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), d);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !std::isfinite(d))
      throw std::invalid_argument("--init: '" + item + "' is not a finite number (expected x,y,z,roll,pitch,yaw)");
    const bool angle = v.size() >= 3;
    if (angle ? !(std::fabs(d) <= kMaxAngleDeg) : !within_world_extent(d))
      throw std::invalid_argument("--init: '" + item +
                                  (angle ? "' is beyond ±3600 degrees" : "' lies beyond the world extent"));
    v.push_back(d);
    if (end == text.size()) break;
    start = end + 1;
  }
  if (v.size() != 6)
    throw std::invalid_argument("--init: " + std::to_string(v.size()) +
                                " values, expected 6 (x,y,z in m, roll,pitch,yaw in degrees)");
  constexpr double deg = std::numbers::pi / 180.0;
  return slam::pose_from_xyzrpy(v[0], v[1], v[2], v[3] * deg, v[4] * deg, v[5] * deg);
}

struct RegisterOptions {
  std::string source, target, init;
  double voxel_m = slam::IcpParams{}.source_voxel.voxel_m;
};

static const RegisterCommand register_register{
    "register", [](CLI::App& app) {
      auto o = std::make_shared<RegisterOptions>();
      auto* cmd = app.add_subcommand("register", "align SRC to TARGET by point-to-plane ICP and print T_target_source");
      cmd->add_option("SRC", o->source, "source cloud (.pcd, .vtk, .csv, .3d)")->required();
      cmd->add_option("TARGET", o->target, "target cloud (.pcd, .vtk, .csv, .3d)")->required();
      cmd->add_option("--init", o->init, "initial T_target_source x,y,z,roll,pitch,yaw (m, degrees)");
      cmd->add_option("--voxel", o->voxel_m, "voxel size of both clouds, m")->capture_default_str();
      return [o]() -> int {
        slam::IcpParams p;
        Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
        PointCloud src, tgt;
        try {
          if (!(o->voxel_m >= 0.001 && o->voxel_m <= 100.0))
            throw std::invalid_argument("--voxel " + std::to_string(o->voxel_m) + ": expected 0.001 to 100 m");
          p.source_voxel.voxel_m = p.target_voxel.voxel_m = o->voxel_m;
          if (!o->init.empty()) T0 = parse_init(o->init);
          src = read_cloud(o->source);
          tgt = read_cloud(o->target);
        } catch (const std::exception& e) {
          std::cerr << "vantage register: " << e.what() << "\n";
          return exit_bad_input;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const slam::IcpTarget target = slam::prepare_target(tgt.view(), p);
        const slam::IcpResult r = slam::align(src.view(), target, T0, p);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const Eigen::Matrix4d M = r.T_target_source.matrix();
        std::printf("T_target_source:\n");
        for (int i = 0; i < 4; ++i) std::printf("  %12.8f %12.8f %12.8f %12.8f\n", M(i, 0), M(i, 1), M(i, 2), M(i, 3));
        const Eigen::Vector3d w = slam::so3_log(r.T_target_source.linear());
        std::printf("translation: %.4f m, rotation: %.4f deg\n", r.T_target_source.translation().norm(),
                    w.norm() * 180.0 / std::numbers::pi);
        std::printf("fitness: %.4f (%zu of %zu points within %.2f m), rmse: %.4f m\n", r.fitness, r.correspondences,
                    r.source_points, p.final_max_distance_m, r.rmse_m);
        std::printf("iterations: %d, converged: %s, time: %.1f ms\n", r.iterations, r.converged ? "yes" : "no", ms);
        if (!r.success) {
          std::cerr << "vantage register: registration of " << o->source << " to " << o->target
                    << " failed: " << r.message << "\n";
          return exit_bad_input;
        }
        return exit_ok;
      };
    }};

}  // namespace
}  // namespace vantage::cli
