// ICP on real scan pairs, one parameter set (IcpParams defaults) for all.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "io/pcd/pcd.hpp"
#include "io/uos/uos.hpp"
#include "io/vtk/csv_cloud.hpp"
#include "kernels/slam/icp.hpp"
#include "tests/support/data.hpp"
#include "tests/support/measured.hpp"

namespace vantage::slam {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

Eigen::Isometry3d read_matrix4(const std::filesystem::path& path) {
  std::ifstream in(path);
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) in >> M(i / 4, i % 4);
  EXPECT_TRUE(in.good()) << path;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

TEST(IcpReal, VelodynePairMatchesReferenceFromIdentityAndPerturbedStarts) {
  VANTAGE_REQUIRE_DATA(dir, "scans/velodyne_pair");
  const auto source = io::read_pcd(dir / "251371071.pcd");
  const auto target = io::read_pcd(dir / "251370668.pcd");
  const Eigen::Isometry3d T_ref = read_matrix4(dir / "relative.txt");
  const IcpParams p;
  const IcpTarget tgt = prepare_target(target.points.view(), p);
  const IcpResult r = align(source.points.view(), tgt, Eigen::Isometry3d::Identity(), p);
  ASSERT_TRUE(r.success) << r.message;
  const double dt = translation_error_m(r.T_target_source, T_ref);
  const double dr = rotation_error_rad(r.T_target_source, T_ref) / deg;
  test::measured() << "velodyne: " << dt * 100 << " cm, " << dr << " deg from relative.txt, " << r.iterations
                   << " iterations, fitness " << r.fitness << "\n";
  EXPECT_LT(dt, 0.03);
  EXPECT_LT(dr, 0.5);
  // The source re-posed by up to 1 m and 10 degrees: the same answer.
  const Eigen::Isometry3d starts[] = {pose_from_xyzrpy(1.0, 0.0, 0.0, 0.0, 0.0, 10 * deg),
                                      pose_from_xyzrpy(-0.6, 0.6, 0.3, 3 * deg, -3 * deg, -8 * deg),
                                      pose_from_xyzrpy(0.0, -0.8, 0.0, 0.0, 5 * deg, 6 * deg)};
  for (const auto& T0 : starts) {
    const IcpResult s = align(source.points.view(), tgt, T0, p);
    ASSERT_TRUE(s.success) << s.message;
    EXPECT_LT(translation_error_m(s.T_target_source, r.T_target_source), 0.01);
    EXPECT_LT(rotation_error_rad(s.T_target_source, r.T_target_source) / deg, 0.05);
  }
}

TEST(IcpReal, LibpointmatcherCarCloudsFromIdentity) {
  VANTAGE_REQUIRE_DATA(dir, "scans/libpointmatcher_outdoor");
  const auto c400 = io::read_csv_cloud(dir / "car_cloud400.csv");
  const auto c401 = io::read_csv_cloud(dir / "car_cloud401.csv");
  const auto list = io::read_csv_transforms(dir / "carCloudList.csv");
  ASSERT_EQ(list.count("car_cloud401.csv"), 1u);
  // carCloudList gives each cloud's pose in a common frame; 400 is the identity.
  const Eigen::Isometry3d T_ref = list.at("car_cloud400.csv").inverse() * list.at("car_cloud401.csv");
  const IcpParams p;
  const IcpTarget tgt = prepare_target(c400.view(), p);
  const IcpResult r = align(c401.view(), tgt, Eigen::Isometry3d::Identity(), p);
  ASSERT_TRUE(r.success) << r.message;
  const double dt = translation_error_m(r.T_target_source, T_ref);
  const double dr = rotation_error_rad(r.T_target_source, T_ref) / deg;
  test::measured() << "car clouds: " << dt * 100 << " cm, " << dr << " deg from carCloudList.csv, " << r.iterations
                   << " iterations, fitness " << r.fitness << "\n";
  EXPECT_LT(dt, 0.05);
  EXPECT_LT(dr, 0.5);
}

TEST(IcpReal, ThreeDtkScan001ToScan000FromOdometryPrior) {
  VANTAGE_REQUIRE_DATA(dir, "scans/3dtk_ordered");
  const io::UosScan s0 = io::read_uos_scan(io::uos_scan_path(dir, 0));
  const io::UosScan s1 = io::read_uos_scan(io::uos_scan_path(dir, 1));
  ASSERT_TRUE(s0.T_world_scan_registered && s1.T_world_scan_registered);
  const Eigen::Isometry3d T_prior = s0.T_world_scan_prior.inverse() * s1.T_world_scan_prior;
  const Eigen::Isometry3d T_ref = s0.T_world_scan_registered->inverse() * *s1.T_world_scan_registered;
  const IcpParams p;
  const auto& a = s0.scan.points;
  const auto& b = s1.scan.points;
  const IcpTarget tgt = prepare_target(CloudView{a.x, a.y, a.z}, p);
  const IcpResult r = align(CloudView{b.x, b.y, b.z}, tgt, T_prior, p);
  const double dt = translation_error_m(r.T_target_source, T_ref);
  const double dr = rotation_error_rad(r.T_target_source, T_ref) / deg;
  test::measured() << "3dtk: prior " << translation_error_m(T_prior, T_ref) * 100 << " cm, "
                   << rotation_error_rad(T_prior, T_ref) / deg << " deg; ICP " << dt * 100 << " cm, " << dr
                   << " deg from .frames, " << r.iterations << " iterations, fitness " << r.fitness << "\n";
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_LT(dt, 0.05);
  EXPECT_LT(dr, 1.0);
}

}  // namespace
}  // namespace vantage::slam
