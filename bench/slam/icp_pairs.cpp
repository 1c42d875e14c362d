#include "bench/slam/icp_pairs.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/scan.hpp"
#include "engine/registration/scan_registration.hpp"
#include "io/pcd/pcd.hpp"
#include "io/uos/uos.hpp"
#include "io/vtk/csv_cloud.hpp"

namespace vantage::bench {
namespace {

constexpr double deg = std::numbers::pi / 180.0;
const std::filesystem::path data = VANTAGE_DATA_DIR;

PointCloud cloud_of(const Scan& s) {
  PointCloud c;
  c.x.assign(s.points.x.begin(), s.points.x.end());
  c.y.assign(s.points.y.begin(), s.points.y.end());
  c.z.assign(s.points.z.begin(), s.points.z.end());
  return c;
}

// A 4x4 row-major matrix in a text file (velodyne_pair/relative.txt).
Eigen::Isometry3d read_rigid_4x4(const std::filesystem::path& file) {
  std::ifstream in(file);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (!(in >> M(r, c)))
        throw std::runtime_error(file.string() + ": entry (" + std::to_string(r) + "," + std::to_string(c) +
                                 ") of the 4x4 matrix is missing or not a number");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

// Simulated full 0.5-degree turns in the `simple` world, 0.8 m / 0.4 m / 6
// degrees apart, registered from the identity as the engine would.
IcpPair full_turn_scans() {
  const sim::World world = sim::make_builtin_world("simple", 1);
  sim::TurretParams turret;
  turret.sweep_deg = 360.0;
  const auto angles = sim::sweep_angles(turret);
  const Eigen::Isometry3d T_world_target = world.T_world_start() * slam::pose_from_xyzrpy(0, 0, 1.0, 0, 0, 0);
  const Eigen::Isometry3d T_move = slam::pose_from_xyzrpy(0.8, 0.4, 0.05, 0.0, 0.0, 6 * deg);
  IcpPair p;
  p.target = cloud_of(scan_from_raw(sim::simulate_sweep(world, T_world_target, {}, angles, 1, 0), 0, {}));
  p.source = cloud_of(scan_from_raw(sim::simulate_sweep(world, T_world_target * T_move, {}, angles, 1, 1), 1, {}));
  p.T_target_source_start = Eigen::Isometry3d::Identity();
  p.T_target_source_reference = T_move;  // the simulator's truth
  p.params = RegistrationParams{}.icp;
  return p;
}

IcpPair velodyne_pair(const std::filesystem::path& dir) {
  IcpPair p;
  p.source = io::read_pcd(dir / "251371071.pcd").points;
  p.target = io::read_pcd(dir / "251370668.pcd").points;
  p.T_target_source_start = Eigen::Isometry3d::Identity();
  p.T_target_source_reference = read_rigid_4x4(dir / "relative.txt");
  return p;
}

IcpPair car_clouds(const std::filesystem::path& dir) {
  IcpPair p;
  p.source = io::read_csv_cloud(dir / "car_cloud401.csv");
  p.target = io::read_csv_cloud(dir / "car_cloud400.csv");
  const auto poses = io::read_csv_transforms(dir / "carCloudList.csv");
  for (const char* name : {"car_cloud400.csv", "car_cloud401.csv"})
    if (!poses.contains(name)) throw std::runtime_error((dir / "carCloudList.csv").string() + ": no row for " + name);
  p.T_target_source_start = Eigen::Isometry3d::Identity();
  p.T_target_source_reference = poses.at("car_cloud400.csv").inverse() * poses.at("car_cloud401.csv");
  return p;
}

// scan001 -> scan000, started from the .pose odometry, measured against the
// .frames registration.
IcpPair threedtk_scans(const std::filesystem::path& dir) {
  const io::UosScan s0 = io::read_uos_scan(io::uos_scan_path(dir, 0));
  const io::UosScan s1 = io::read_uos_scan(io::uos_scan_path(dir, 1));
  if (!s0.T_world_scan_registered || !s1.T_world_scan_registered)
    throw std::runtime_error(dir.string() + ": scan000/scan001 need a .frames file for the reference");
  IcpPair p;
  p.source = cloud_of(s1.scan);
  p.target = cloud_of(s0.scan);
  p.T_target_source_start = s0.T_world_scan_prior.inverse() * s1.T_world_scan_prior;
  p.T_target_source_reference = s0.T_world_scan_registered->inverse() * *s1.T_world_scan_registered;
  return p;
}

const char* data_set(IcpPairId id) {
  switch (id) {
    case IcpPairId::full_turn_scans: return nullptr;
    case IcpPairId::velodyne_pair: return "scans/velodyne_pair";
    case IcpPairId::car_clouds: return "scans/libpointmatcher_outdoor";
    case IcpPairId::threedtk_scans: return "scans/3dtk_ordered";
  }
  return nullptr;
}

IcpPair load(IcpPairId id, const std::filesystem::path& dir) {
  switch (id) {
    case IcpPairId::full_turn_scans: return full_turn_scans();
    case IcpPairId::velodyne_pair: return velodyne_pair(dir);
    case IcpPairId::car_clouds: return car_clouds(dir);
    case IcpPairId::threedtk_scans: return threedtk_scans(dir);
  }
  throw std::logic_error("unknown ICP pair");
}

}  // namespace

const IcpPair* icp_pair(IcpPairId id) {
  static std::array<std::optional<IcpPair>, 4> pairs;
  static std::mutex m;
  const std::lock_guard lock(m);
  auto& slot = pairs[static_cast<std::size_t>(id)];
  if (!slot) {
    const char* set = data_set(id);
    const std::filesystem::path dir = set ? data / set : data;
    if (set && !std::filesystem::exists(dir)) return nullptr;
    slot = load(id, dir);
  }
  return &*slot;
}

const IcpPair* icp_pair_or_skip(IcpPairId id, benchmark::State& state) {
  const IcpPair* pair = icp_pair(id);
  if (!pair) state.SkipWithError((std::string("data set ") + data_set(id) + " is absent").c_str());
  return pair;
}

void set_error_counters(benchmark::State& state, const IcpPair& pair, const Eigen::Isometry3d& T_target_source) {
  state.counters["error_cm"] = 100 * slam::translation_error_m(T_target_source, pair.T_target_source_reference);
  state.counters["error_deg"] = slam::rotation_error_rad(T_target_source, pair.T_target_source_reference) / deg;
}

}  // namespace vantage::bench
