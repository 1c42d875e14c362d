#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include "io/uos/uos.hpp"
#include "io/uos/uos_frame.hpp"
#include "kernels/core/random.hpp"
#include "tests/support/data.hpp"
#include "tests/support/files.hpp"
#include "tests/support/measured.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

fs::path scratch(const std::string& name) { return test::scratch_dir("io_uos", name); }
void spit(const fs::path& p, const std::string& text) { test::write_bytes(p, text); }

double angle_between(const PointBuffer& p, std::size_t i, std::size_t j) {
  const Eigen::Vector3d a(p.x[i], p.y[i], p.z[i]);
  const Eigen::Vector3d b(p.x[j], p.y[j], p.z[j]);
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// ----------------------------------------------------------- conventions --

TEST(UosFrame, AxisMapIsAReflectionAndTransformsConjugate) {
  const Eigen::Matrix3d a = uos::axes_ours_from_3dtk();
  EXPECT_NEAR(-1.0, a.determinant(), 1e-12);
  // 3DTK forward (z), right (x), up (y) -> ours +x, -y, +z.
  EXPECT_TRUE(uos::point_to_ours({0, 0, 100}).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(uos::point_to_ours({100, 0, 0}).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(uos::point_to_ours({0, 100, 0}).isApprox(Eigen::Vector3d(0, 0, 1)));

  for (std::uint64_t k = 0; k < 50; ++k) {
    const Eigen::Vector3d theta(rng::normal(1, k, 0), rng::normal(1, k, 1), rng::normal(1, k, 2));
    const Eigen::Vector3d t(100 * rng::normal(2, k, 0), 100 * rng::normal(2, k, 1), 100 * rng::normal(2, k, 2));
    const Eigen::Vector3d p(300 * rng::normal(3, k, 0), 300 * rng::normal(3, k, 1), 300 * rng::normal(3, k, 2));
    const Eigen::Matrix3d r = uos::rotation_from_3dtk_euler(theta);
    const Eigen::Isometry3d ours = uos::transform_to_ours(r, t);
    // Moving then converting == converting then moving.
    EXPECT_LT((uos::point_to_ours(r * p + t) - ours * uos::point_to_ours(p)).norm(), 1e-9);
    EXPECT_NEAR(1.0, ours.linear().determinant(), 1e-9);
  }
}

TEST(UosFrame, EulerMatchesSlam6dAndYawIsAboutOurUp) {
  // slam6D's EulerToMatrix4, written out for angles (rx, ry, rz).
  const double rx = 0.3, ry = -0.7, rz = 1.1;
  const double sx = std::sin(rx), cx = std::cos(rx), sy = std::sin(ry), cy = std::cos(ry);
  const double sz = std::sin(rz), cz = std::cos(rz);
  const std::array<double, 16> m = {cy * cz,
                                    sx * sy * cz + cx * sz,
                                    -cx * sy * cz + sx * sz,
                                    0,
                                    -cy * sz,
                                    -sx * sy * sz + cx * cz,
                                    cx * sy * sz + sx * cz,
                                    0,
                                    sy,
                                    -sx * cy,
                                    cx * cy,
                                    0,
                                    1,
                                    2,
                                    3,
                                    1};
  const Eigen::Matrix4d t = uos::matrix_from_column_major(m);
  const Eigen::Matrix3d r = uos::rotation_from_3dtk_euler({rx, ry, rz});
  EXPECT_LT((t.topLeftCorner<3, 3>() - r).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.topRightCorner<3, 1>() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);

  // A pure rotation about 3DTK's up axis y is a rotation about our z.
  const Eigen::Isometry3d yaw = uos::pose_to_T_world_scan({0, 0, 0}, {0, 30, 0});
  const Eigen::AngleAxisd aa(yaw.linear());
  EXPECT_NEAR(30.0 * kDeg, aa.angle(), 1e-12);
  EXPECT_NEAR(-1.0, aa.axis().z(), 1e-12) << "left-handed: +theta_y turns clockwise seen from above";
  // Translation: 3DTK (x right, y up, z forward) cm -> ours metres.
  const Eigen::Isometry3d moved = uos::pose_to_T_world_scan({10, 20, 300}, {0, 0, 0});
  EXPECT_TRUE(moved.translation().isApprox(Eigen::Vector3d(3.0, -0.1, 0.2)));
}

// ------------------------------------------------------------- real data --

TEST(UosRead, RealScansAreOrganizedProfilesOfBeams) {
  VANTAGE_REQUIRE_DATA(dir, "scans/3dtk_ordered");
  for (unsigned index = 0; index < 3; ++index) {
    const UosScan s = read_uos_scan(uos_scan_path(dir, index));
    const PointBuffer& p = s.scan.points;
    EXPECT_EQ(index, s.scan.id);
    // 81,360 points: 226 profiles (nodding steps) of 360 beams, file order kept.
    ASSERT_EQ(81360u, p.size());
    EXPECT_EQ(226u, p.rows);
    EXPECT_EQ(360u, p.cols);
    EXPECT_EQ(p.rows, s.scan.fan.rows);
    EXPECT_NEAR(0.5 * kDeg, s.scan.fan.beam_step_rad, 1e-12);
    std::size_t valid = 0, close = 0, none = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::uint8_t f = p.flags[i];
      valid += f == point_flag::valid;
      close += f == point_flag::too_close;
      none += f == point_flag::no_return;
      if (f == point_flag::valid) {
        ASSERT_GE(p.range[i], 0.48f);
        ASSERT_LT(p.range[i], 32.7f);
      } else {
        ASSERT_EQ(0.0f, p.range[i]);
      }
    }
    EXPECT_EQ(p.size(), valid + close + none);
    EXPECT_GT(close, 1000u) << "the robot's own body returns below 0.48 m";
    EXPECT_GT(none, 500u) << "no-echo readings at 32.77 m";
    EXPECT_GT(valid, 70000u);
    // Beam neighbours and profile neighbours are both about 0.5 deg apart.
    std::vector<double> along_beams, along_profiles;
    for (std::uint32_t r = 0; r + 1 < p.rows; r += 5) {
      for (std::uint32_t c = 20; c + 1 < p.cols - 20; c += 7) {
        const std::size_t i = p.view().index(r, c);
        if (!is_valid(p.flags[i])) continue;
        if (is_valid(p.flags[i + 1])) along_beams.push_back(angle_between(p, i, i + 1));
        if (is_valid(p.flags[i + p.cols])) along_profiles.push_back(angle_between(p, i, i + p.cols));
      }
    }
    EXPECT_NEAR(0.5, median(along_beams) / kDeg, 0.05);
    EXPECT_NEAR(0.5, median(along_profiles) / kDeg, 0.1);
    // The nodding step itself, seen by the middle beam (perpendicular to the
    // nodding axis; beams nearer the axis sweep less, like our turret's poles).
    EXPECT_NEAR(0.517, s.scan.profile_step_rad / kDeg, 0.01);
    test::measuredf("[ uos ] scan%03u: %zu valid, %zu too close, %zu no echo; profile step %.3f deg\n", index, valid,
                    close, none, s.scan.profile_step_rad / kDeg);
  }
}

TEST(UosRead, AxesPutTheFloorBelowAndBeamZeroToTheRight) {
  VANTAGE_REQUIRE_DATA(path, "scans/3dtk_ordered/scan000.3d");
  const PointBuffer p = read_uos_points(path);
  // Profile 0 looks down and ahead: its middle beams hit the floor in front.
  std::vector<double> floor_z;
  for (std::uint32_t c = 150; c < 210; ++c) {
    const std::size_t i = p.view().index(0, c);
    if (!is_valid(p.flags[i])) continue;
    EXPECT_GT(p.x[i], 0.2f);
    floor_z.push_back(p.z[i]);
  }
  ASSERT_GT(floor_z.size(), 40u);
  EXPECT_NEAR(-0.38, median(floor_z), 0.05) << "sensor about 38 cm above the floor";
  // Beam 0 lies on the nodding axis, to the right (-y); the last beam to the left.
  for (std::uint32_t r = 60; r < 70; ++r) {
    const std::size_t first = p.view().index(r, 0), last = p.view().index(r, p.cols - 1);
    if (is_valid(p.flags[first])) {
      EXPECT_LT(p.y[first] / p.range[first], -0.99f);
    }
    if (is_valid(p.flags[last])) {
      EXPECT_GT(p.y[last] / p.range[last], 0.99f);
    }
  }
}

TEST(UosRead, PoseAndFramesInOurFrames) {
  VANTAGE_REQUIRE_DATA(dir, "scans/3dtk_ordered");
  const UosScan s0 = read_uos_scan(uos_scan_path(dir, 0));
  EXPECT_TRUE(s0.T_world_scan_prior.isApprox(Eigen::Isometry3d::Identity()));
  ASSERT_TRUE(s0.T_world_scan_registered.has_value());
  EXPECT_TRUE(s0.T_world_scan_registered->isApprox(Eigen::Isometry3d::Identity()));

  const UosScan s1 = read_uos_scan(uos_scan_path(dir, 1));
  // scan001.pose: -3.10605 -7.50803 156.917 cm -> x = 1.56917, y = 0.0310605, z = -0.0750803 m.
  EXPECT_LT((s1.T_world_scan_prior.translation() - Eigen::Vector3d(1.56917, 0.0310605, -0.0750803)).norm(), 1e-9);
  // theta_y = -0.852409 deg about 3DTK's up axis: in a left-handed frame a
  // positive theta_y turns forward towards the right, so this is +0.852 deg of
  // yaw about our z (counter-clockwise seen from above).
  const Eigen::Vector3d fwd = s1.T_world_scan_prior.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(0.852409, std::atan2(fwd.y(), fwd.x()) / kDeg, 0.02);
  // .frames: three lines, the last one is the final registration.
  ASSERT_EQ(3u, s1.frames.size());
  ASSERT_TRUE(s1.T_world_scan_registered.has_value());
  EXPECT_LT((s1.T_world_scan_registered->translation() - Eigen::Vector3d(1.56796, 0.036331, -0.0908315)).norm(), 1e-9);
  EXPECT_EQ(2, s1.frames.back().algorithm);
  EXPECT_TRUE(s1.scan.T_world_scan.isApprox(*s1.T_world_scan_registered));
  EXPECT_TRUE(s1.scan.prior.T_world_sensor.isApprox(s1.T_world_scan_prior));
  EXPECT_NEAR(1.0, s1.T_world_scan_registered->linear().determinant(), 1e-12);
}

// KD-tree over a scan's valid points, transformed into the world.
struct WorldCloud {
  std::vector<Eigen::Vector3f> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<Eigen::Index>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, WorldCloud>, WorldCloud, 3>;

WorldCloud world_points(const PointBuffer& p, const Eigen::Isometry3d& T_world_scan, std::size_t every) {
  WorldCloud c;
  const Eigen::Isometry3f t = T_world_scan.cast<float>();
  for (std::size_t i = 0; i < p.size(); i += every) {
    if (is_valid(p.flags[i])) c.pts.push_back(t * Eigen::Vector3f(p.x[i], p.y[i], p.z[i]));
  }
  return c;
}

// Distance of each query point to the plane through its 10 nearest model
// points (NaN where the neighbourhood is not a plane or farther than 0.3 m):
// unlike the raw nearest-neighbour distance it does not grow with the spacing.
std::vector<double> plane_distances(const Tree& tree, const WorldCloud& model, const WorldCloud& query) {
  constexpr unsigned k = 10;
  std::vector<double> d(query.pts.size(), NAN);
  unsigned idx[k];
  float dist2[k];
  for (std::size_t q = 0; q < query.pts.size(); ++q) {
    if (tree.knnSearch(query.pts[q].data(), k, idx, dist2) < k || dist2[k - 1] > 0.09f) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (unsigned j = 0; j < k; ++j) mean += model.pts[idx[j]].cast<double>();
    mean /= k;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (unsigned j = 0; j < k; ++j) {
      const Eigen::Vector3d e = model.pts[idx[j]].cast<double>() - mean;
      cov += e * e.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    if (es.eigenvalues()(0) > 0.05 * es.eigenvalues()(1)) continue;  // not planar
    d[q] = std::fabs(es.eigenvectors().col(0).dot(query.pts[q].cast<double>() - mean));
  }
  return d;
}

// Point-to-plane distances of `query` (every 5th point) against all of `model`,
// each placed in the world by the given pose.
std::vector<double> residuals(const UosScan& model_scan, const Eigen::Isometry3d& T_world_model,
                              const UosScan& query_scan, const Eigen::Isometry3d& T_world_query) {
  WorldCloud model = world_points(model_scan.scan.points, T_world_model, 1);
  Tree tree(3, model, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  return plane_distances(tree, model, world_points(query_scan.scan.points, T_world_query, 5));
}

TEST(UosRead, FramesRegisterOverlappingScansBetterThanOdometry) {
  VANTAGE_REQUIRE_DATA(dir, "scans/3dtk_ordered");
  for (unsigned a = 0; a < 2; ++a) {
    const UosScan s0 = read_uos_scan(uos_scan_path(dir, a));
    const UosScan s1 = read_uos_scan(uos_scan_path(dir, a + 1));
    // Both scans by their registration, then both by their odometry priors.
    const std::vector<double> d_reg = residuals(s0, *s0.T_world_scan_registered, s1, *s1.T_world_scan_registered);
    const std::vector<double> d_odo = residuals(s0, s0.T_world_scan_prior, s1, s1.T_world_scan_prior);
    ASSERT_EQ(d_reg.size(), d_odo.size());
    // The overlap: points with a planar neighbourhood in the other scan under both.
    std::vector<double> reg, odo;
    for (std::size_t i = 0; i < d_reg.size(); ++i) {
      if (!std::isnan(d_reg[i]) && !std::isnan(d_odo[i])) {
        reg.push_back(d_reg[i]);
        odo.push_back(d_odo[i]);
      }
    }
    ASSERT_GT(reg.size(), 3000u) << "scans " << a << " and " << a + 1 << " overlap";
    const double med_reg = median(reg);
    const double med_odo = median(odo);
    test::measuredf(
        "[ uos ] scan%03u on scan%03u, %zu overlap points: median point-to-plane %.4f m with "
        ".frames, %.4f m with .pose\n",
        a + 1, a, reg.size(), med_reg, med_odo);
    EXPECT_LT(med_reg, 0.03) << "registered scans agree within a few cm";
    EXPECT_GE(med_odo, med_reg) << "the odometry prior is not better than the registration";
  }
}

// ------------------------------------------------------------- malformed --

std::string error_of(const fs::path& path, const UosOptions& options = {}) {
  try {
    (void)read_uos_scan(path, options);
  } catch (const UosError& e) {
    return e.what();
  }
  return "";
}

void expect_parts(const std::string& msg, const std::vector<std::string>& parts) {
  ASSERT_FALSE(msg.empty()) << "expected an error";
  for (const std::string& part : parts) EXPECT_NE(std::string::npos, msg.find(part)) << msg;
}

// A tiny valid scan: 2 profiles of 3 beams, with its pose and frames.
fs::path tiny_scan(const fs::path& dir) {
  spit(dir / "scan007.3d", "3 x 2\n100 0 0\n0 100 0\n0 0 100\n0 0 0\n10 0 0\n-100 0 5000\n");
  spit(dir / "scan007.pose", "10 20 300\n0 90 0\n");
  spit(dir / "scan007.frames", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n");
  return dir / "scan007.3d";
}

TEST(UosErrors, ValidTinyScan) {
  const fs::path dir = scratch("tiny");
  const UosScan s = read_uos_scan(tiny_scan(dir), UosOptions{.cols = 3});
  EXPECT_EQ(7u, s.scan.id);
  EXPECT_EQ(2u, s.scan.points.rows);
  const std::vector<std::uint8_t> flags = {point_flag::valid,     point_flag::valid,     point_flag::valid,
                                           point_flag::no_return, point_flag::too_close, point_flag::no_return};
  EXPECT_EQ(flags, std::vector<std::uint8_t>(s.scan.points.flags.begin(), s.scan.points.flags.end()));
  EXPECT_FLOAT_EQ(-1.0f, s.scan.points.y[0]);  // 3DTK x right -> our -y
  EXPECT_FLOAT_EQ(1.0f, s.scan.points.z[1]);   // 3DTK y up -> our z
  EXPECT_FLOAT_EQ(1.0f, s.scan.points.x[2]);   // 3DTK z forward -> our x
  EXPECT_TRUE(s.T_world_scan_prior.translation().isApprox(Eigen::Vector3d(3.0, -0.1, 0.2)));
}

TEST(UosErrors, MalformedFilesNameFileAndLine) {
  const fs::path dir = scratch("malformed");
  const fs::path scan = tiny_scan(dir);
  const UosOptions three{.cols = 3};
  spit(scan, "100 0 0\n0 1O0 0\n0 0 100\n0 0 0\n10 0 0\n1 1 1\n");
  expect_parts(error_of(scan, three), {"scan007.3d", "line 2", "bad number '1O0'", "for y"});
  spit(scan, "100 0 0\n0 100\n0 0 100\n0 0 0\n10 0 0\n1 1 1\n");
  expect_parts(error_of(scan, three), {"scan007.3d", "line 2", "expected 3 numbers", "found 2"});
  spit(scan, "100 0 0\n0 100 0\n0 0 nan\n0 0 0\n10 0 0\n1 1 1\n");
  expect_parts(error_of(scan, three), {"scan007.3d", "line 3", "non-finite z"});
  spit(scan, "100 0 0\n0 100 0\n0 0 100\n0 0 0\n10 0 0\n");
  expect_parts(error_of(scan, three), {"scan007.3d", "5 points", "3-beam profiles"});
  expect_parts(error_of(scan, UosOptions{.cols = 3, .rows = 2}), {"scan007.3d", "5 points", "expected 2 profiles"});
  spit(scan, "");
  expect_parts(error_of(scan, three), {"scan007.3d", "no points"});

  tiny_scan(dir);
  spit(dir / "scan007.pose", "10 20 300\n0 90\n");
  expect_parts(error_of(scan, three), {"scan007.pose", "line 2", "rx ry rz", "found 2"});
  spit(dir / "scan007.pose", "10 20 300\n");
  expect_parts(error_of(scan, three), {"scan007.pose", "line 2", "missing the angle line"});
  spit(dir / "scan007.pose", "10 20 300\n0 0 0\n7\n");
  expect_parts(error_of(scan, three), {"scan007.pose", "line 3", "unexpected data"});
  fs::remove(dir / "scan007.pose");
  expect_parts(error_of(scan, three), {"scan007.pose", "cannot open"});
  EXPECT_EQ("", error_of(scan, UosOptions{.cols = 3, .require_pose = false}));

  tiny_scan(dir);
  spit(dir / "scan007.frames", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 2\n");
  expect_parts(error_of(scan, three), {"scan007.frames", "line 2", "expected 17 numbers", "found 16"});
  spit(dir / "scan007.frames", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 2\n");
  expect_parts(error_of(scan, three), {"scan007.frames", "line 1", "not a rotation"});
  spit(dir / "scan007.frames", "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 2 1\n");
  expect_parts(error_of(scan, three), {"scan007.frames", "line 1", "not a rigid transform"});
  spit(dir / "scan007.frames", "\n\n");
  expect_parts(error_of(scan, three), {"scan007.frames", "no frames"});
  fs::remove(dir / "scan007.frames");
  EXPECT_EQ("", error_of(scan, three)) << "frames are optional";
}

// Truncations and byte flips of a valid scan text parse or throw UosError, never crash.
TEST(UosFuzz, TruncationsAndFlipsNeverCrash) {
  std::string good = "4 x 2\n";
  for (int i = 0; i < 8; ++i)
    good += std::to_string(10 * i - 35) + ".25 -" + std::to_string(i) + "e1 " + std::to_string(90 + i) + "\n";
  EXPECT_EQ(8u, parse_uos_points(good, "fuzz.3d", UosOptions{.cols = 4}).size());
  int parsed = 0, rejected = 0;
  for (std::uint64_t trial = 0; trial < 3000; ++trial) {
    std::string bytes = good;
    const auto pick = [&](std::uint64_t k, std::size_t n) {
      return static_cast<std::size_t>(rng::key(77, trial, k) % n);
    };
    for (std::size_t f = 0, flips = pick(0, 4); f < flips; ++f) {
      bytes[pick(1 + 2 * f, bytes.size())] = static_cast<char>(pick(2 + 2 * f, 256));
    }
    if (pick(20, 2) == 0) bytes.resize(pick(21, bytes.size() + 1));
    try {
      (void)parse_uos_points(bytes, "fuzz.3d", UosOptions{.cols = 4});
      ++parsed;
    } catch (const UosError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not a UosError: " << e.what();
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace vantage::io
