// Pose graph: analytic Jacobians against central differences (GTSAM style),
// a synthetic loop, the real parking-garage graph against Ceres' minimum.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <chrono>
#include <cstring>

#include "io/g2o/g2o.hpp"
#include "kernels/core/random.hpp"
#include "kernels/slam/pose_graph.hpp"
#include "tests/support/data.hpp"
#include "tests/support/measured.hpp"

namespace vantage::slam {
namespace {

Vector6d random_increment(std::uint64_t seed, std::uint64_t stream, double t_scale, double r_scale) {
  Vector6d d;
  for (int k = 0; k < 6; ++k)
    d(k) = rng::normal(seed, stream, static_cast<std::uint64_t>(k)) * (k < 3 ? t_scale : r_scale);
  return d;
}

Eigen::Isometry3d random_pose(std::uint64_t seed, std::uint64_t stream, double t_scale, double r_scale) {
  const Vector6d d = random_increment(seed, stream, t_scale, r_scale);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(d.tail<3>());
  T.translation() = d.head<3>();
  return T;
}

TEST(PoseGraphJacobian, MatchesCentralDifferences) {
  for (std::uint64_t trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d Ta = random_pose(7, 3 * trial, 5.0, 1.0);
    const Eigen::Isometry3d Tb = random_pose(7, 3 * trial + 1, 5.0, 1.0);
    PoseEdge e;
    // A measurement near, but not at, the estimate: a non-zero rotation residual.
    e.T_from_to = Ta.inverse() * Tb * random_pose(7, 3 * trial + 2, 0.2, 0.3);
    const auto lin = edge_residual(Ta, Tb, e);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vector6d d = Vector6d::Zero();
      d(k) = h;
      const Vector6d num_a =
          (edge_residual(apply_increment(Ta, d), Tb, e).r - edge_residual(apply_increment(Ta, -d), Tb, e).r) / (2 * h);
      const Vector6d num_b =
          (edge_residual(Ta, apply_increment(Tb, d), e).r - edge_residual(Ta, apply_increment(Tb, -d), e).r) / (2 * h);
      EXPECT_LT((num_a - lin.J_from.col(k)).norm(), 1e-6) << "trial " << trial << " from column " << k;
      EXPECT_LT((num_b - lin.J_to.col(k)).norm(), 1e-6) << "trial " << trial << " to column " << k;
    }
  }
}

TEST(PoseGraphJacobian, PriorMatchesCentralDifferences) {
  for (std::uint64_t trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = random_pose(17, 2 * trial, 5.0, 1.0);
    NodePrior q;
    q.T_world_node = T * random_pose(17, 2 * trial + 1, 0.5, 0.4);  // a non-zero residual
    const auto lin = prior_residual(T, q);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vector6d d = Vector6d::Zero();
      d(k) = h;
      const Vector6d num =
          (prior_residual(apply_increment(T, d), q).r - prior_residual(apply_increment(T, -d), q).r) / (2 * h);
      EXPECT_LT((num - lin.J.col(k)).norm(), 1e-6) << "trial " << trial << " column " << k;
    }
  }
}

TEST(PoseGraphJacobian, ResidualVanishesAtTheMeasurement) {
  const Eigen::Isometry3d Ta = random_pose(9, 0, 3.0, 0.5), Tb = random_pose(9, 1, 3.0, 0.5);
  PoseEdge e;
  e.T_from_to = Ta.inverse() * Tb;
  EXPECT_LT(edge_residual(Ta, Tb, e).r.norm(), 1e-12);
  e.T_from_to.translation().x() += 0.1;
  EXPECT_NEAR(edge_residual(Ta, Tb, e).r.norm(), 0.1, 1e-12);
}

// A square loop of 40 poses with odometry noise and one loop closure: the
// optimiser reaches the exactly consistent solution of a noise-free graph.
TEST(PoseGraphOptimise, RecoversANoiseFreeLoopFromDriftedStart) {
  PoseGraph g;
  std::vector<Eigen::Isometry3d> truth;
  for (int i = 0; i < 40; ++i) {
    const double a = 2.0 * 3.14159265358979 * i / 40.0;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = so3_exp(Eigen::Vector3d(0.05 * std::sin(a), 0.0, a));
    T.translation() = Eigen::Vector3d(10 * std::cos(a), 10 * std::sin(a), 0.5 * std::sin(2 * a));
    truth.push_back(T);
  }
  for (std::uint32_t i = 0; i < 40; ++i) {
    const std::uint32_t j = (i + 1) % 40;
    g.edges.push_back(PoseEdge{i, j, truth[i].inverse() * truth[j], Matrix6d::Identity() * 10.0});
  }
  g.edges.push_back(PoseEdge{5, 25, truth[5].inverse() * truth[25], Matrix6d::Identity()});
  g.T_world_node.push_back(truth[0]);
  for (std::uint32_t i = 1; i < 40; ++i)  // drifting dead reckoning
    g.T_world_node.push_back(g.T_world_node.back() * g.edges[i - 1].T_from_to * random_pose(3, i, 0.05, 0.02));
  const double before = chi2(g);
  const PoseGraphResult r = optimise(g);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_GT(before, 1.0);
  EXPECT_LT(r.chi2_final, 1e-12);
  double worst = 0.0;
  for (int i = 0; i < 40; ++i)
    worst = std::max(worst, (g.T_world_node[static_cast<std::size_t>(i)].translation() -
                             truth[static_cast<std::size_t>(i)].translation())
                                .norm());
  EXPECT_LT(worst, 1e-6);
}

// The two CHOLMOD factorisations store opposite triangles of H; with a gauge
// node in the middle of the ordering both must reach the same poses.
TEST(PoseGraphOptimise, SimplicialAndSupernodalAgree) {
  PoseGraph g;
  std::vector<Eigen::Isometry3d> truth;
  for (std::uint32_t i = 0; i < 30; ++i) truth.push_back(random_pose(7, i, 5.0, 3.0));
  for (std::uint32_t i = 0; i < 30; ++i) {
    for (std::uint32_t step : {1u, 7u}) {
      const std::uint32_t j = (i + step) % 30;
      Matrix6d info = Matrix6d::Identity() * (1.0 + i % 3);
      info(0, 4) = info(4, 0) = 0.3;  // couple translation and rotation
      g.edges.push_back(
          PoseEdge{i, j, truth[i].inverse() * truth[j] * random_pose(11, 30 * step + i, 0.05, 0.02), info});
    }
  }
  for (std::uint32_t i = 0; i < 30; ++i) g.T_world_node.push_back(truth[i] * random_pose(13, i, 0.3, 0.1));
  g.fixed.assign(30, 0);
  g.fixed[17] = 1;
  PoseGraph h = g;
  const Eigen::Matrix4d gauge = g.T_world_node[17].matrix();
  PoseGraphParams simplicial, supernodal;
  supernodal.factorisation = CholmodFactorisation::supernodal;
  const PoseGraphResult a = optimise(g, simplicial);
  const PoseGraphResult b = optimise(h, supernodal);
  EXPECT_TRUE(a.converged) << a.termination;
  EXPECT_TRUE(b.converged) << b.termination;
  EXPECT_LT(a.chi2_final, 0.5 * a.chi2_initial);
  EXPECT_NEAR(a.chi2_final, b.chi2_final, 1e-9 * a.chi2_final);
  EXPECT_EQ(g.T_world_node[17].matrix(), gauge);
  EXPECT_EQ(h.T_world_node[17].matrix(), gauge);
  for (std::size_t i = 0; i < 30; ++i)
    EXPECT_LT((g.T_world_node[i].matrix() - h.T_world_node[i].matrix()).cwiseAbs().maxCoeff(), 1e-7) << "node " << i;
}

// A chain with absolute priors and no fixed node: the priors hold the gauge,
// and the optimum balances them against the edges (one node, two priors:
// the information-weighted mean).
TEST(PoseGraphOptimise, AbsolutePriorsHoldTheGauge) {
  PoseGraph g;
  g.T_world_node = {pose_from_xyzrpy(0, 0, 0, 0, 0, 0), pose_from_xyzrpy(1.3, 0.2, 0, 0, 0, 0.1)};
  g.fixed = {0, 0};
  g.edges.push_back(PoseEdge{0, 1, pose_from_xyzrpy(1, 0, 0, 0, 0, 0), Matrix6d::Identity() * 1e4});
  g.priors.push_back(NodePrior{0, pose_from_xyzrpy(0.2, 0, 0, 0, 0, 0), Matrix6d::Identity()});
  g.priors.push_back(NodePrior{0, pose_from_xyzrpy(0.5, 0, 0, 0, 0, 0), Matrix6d::Identity() * 2.0});
  g.priors.push_back(NodePrior{1, pose_from_xyzrpy(1.4, 0, 0, 0, 0, 0), Matrix6d::Identity()});
  const PoseGraphResult r = optimise(g);
  EXPECT_TRUE(r.converged) << r.termination;
  // x0 and x1 = x0 + 1 (stiff edge): minimise (x0-0.2)^2 + 2 (x0-0.5)^2 + (x0+1-1.4)^2.
  EXPECT_NEAR(g.T_world_node[0].translation().x(), (0.2 + 1.0 + 0.4) / 4.0, 1e-3);
  EXPECT_NEAR(g.T_world_node[1].translation().x(), g.T_world_node[0].translation().x() + 1.0, 1e-3);
  EXPECT_NEAR(g.T_world_node[1].translation().y(), 0.0, 1e-3);
  EXPECT_NEAR(chi2(g), r.chi2_final, 1e-12);
}

TEST(PoseGraphOptimise, NodesHeldOnlyByPriorsMoveToThem) {
  // No edge between free nodes (the registrar's graph after its first scan):
  // the empty block pattern, which AMD refuses, must still be solved.
  for (const auto f : {CholmodFactorisation::supernodal, CholmodFactorisation::simplicial}) {
    PoseGraph g;
    g.T_world_node = {pose_from_xyzrpy(0, 0, 0, 0, 0, 0), pose_from_xyzrpy(3, 0, 0, 0, 0, 0)};
    g.fixed = {0, 0};
    g.priors.push_back(NodePrior{0, pose_from_xyzrpy(0.3, -0.2, 0.1, 0, 0, 0.05), Matrix6d::Identity()});
    g.priors.push_back(NodePrior{1, pose_from_xyzrpy(2.5, 1, 0, 0, 0, 0), Matrix6d::Identity()});
    PoseGraphParams p;
    p.factorisation = f;
    const PoseGraphResult r = optimise(g, p);
    EXPECT_TRUE(r.converged) << r.termination;
    EXPECT_LT((g.T_world_node[0].matrix() - g.priors[0].T_world_node.matrix()).norm(), 1e-9);
    EXPECT_LT((g.T_world_node[1].matrix() - g.priors[1].T_world_node.matrix()).norm(), 1e-9);
  }
}

TEST(PoseGraphOptimise, RejectsBadPriors) {
  PoseGraph g;
  g.T_world_node.assign(2, Eigen::Isometry3d::Identity());
  g.priors.push_back(NodePrior{2, Eigen::Isometry3d::Identity(), Matrix6d::Identity()});
  EXPECT_THROW(optimise(g), std::invalid_argument);
  g.priors[0].node = 1;
  g.priors[0].T_world_node.translation().x() = std::nan("");
  try {
    optimise(g);
    ADD_FAILURE() << "a NaN prior was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("prior 0 (node 1) has a non-finite pose"), std::string::npos) << e.what();
  }
}

TEST(PoseGraphOptimise, RejectsEdgesToMissingNodes) {
  PoseGraph g;
  g.T_world_node.assign(2, Eigen::Isometry3d::Identity());
  g.edges.push_back(PoseEdge{0, 2, Eigen::Isometry3d::Identity(), Matrix6d::Identity()});
  EXPECT_THROW(optimise(g), std::invalid_argument);
}

// An information matrix weighs every error direction by >= 0; one that does
// not (indefinite, or not symmetric) would drive chi2 below zero.
TEST(PoseGraphOptimise, RejectsInformationThatIsNotPositiveSemiDefinite) {
  PoseGraph g;
  g.T_world_node.assign(2, Eigen::Isometry3d::Identity());
  g.edges.push_back(PoseEdge{0, 1, Eigen::Isometry3d::Identity(), Matrix6d::Identity()});
  g.edges[0].information(2, 2) = -5.0;
  try {
    optimise(g);
    ADD_FAILURE() << "an indefinite information was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("edge 0 has an information matrix that is not symmetric positive semi-definite"),
        std::string::npos)
        << e.what();
  }
  g.edges[0].information = Matrix6d::Identity();
  g.edges[0].information(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(optimise(g), std::invalid_argument);
  g.priors.push_back(NodePrior{1, Eigen::Isometry3d::Identity(), -Matrix6d::Identity()});
  g.edges[0].information = Matrix6d::Identity();
  EXPECT_THROW(optimise(g), std::invalid_argument);
  // Semi-definite is fine: an edge that constrains x alone.
  g.priors.clear();
  g.edges[0].information = Matrix6d::Zero();
  g.edges[0].information(0, 0) = 1.0;
  g.edges.push_back(PoseEdge{0, 1, Eigen::Isometry3d::Identity(), Matrix6d::Identity()});
  EXPECT_NO_THROW(optimise(g));
}

struct GarageRun {
  PoseGraphResult result;
  std::vector<Eigen::Isometry3d> poses;
};

GarageRun run_garage(const std::filesystem::path& file, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  io::G2oGraph g = io::read_g2o(file);
  GarageRun run;
  run.result = optimise(g.graph);
  run.poses = g.graph.T_world_node;
  return run;
}

TEST(PoseGraphOptimise, ParkingGarageReachesCeresMinimumDeterministically) {
  VANTAGE_REQUIRE_DATA(file, "posegraph/parking_garage/parking-garage.g2o");
  const auto t0 = std::chrono::steady_clock::now();
  const GarageRun a = run_garage(file, 2);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  test::measured() << "parking garage: chi2/2 " << a.result.chi2_initial / 2 << " -> " << a.result.chi2_final / 2
                   << " in " << a.result.iterations << " iterations (" << a.result.accepted << " accepted, "
                   << a.result.termination << "), " << ms << " ms with reading\n";
  // Ceres 2.1 from the same start: 1/2 chi2 8362.7 -> 0.6342.
  EXPECT_NEAR(a.result.chi2_initial / 2, 8362.7, 0.1);
  EXPECT_TRUE(a.result.converged) << a.result.termination;
  EXPECT_NEAR(a.result.chi2_final / 2, 0.6342, 0.6342e-3);
  const GarageRun b = run_garage(file, 1);
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  EXPECT_EQ(a.result.chi2_final, b.result.chi2_final);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  EXPECT_EQ(0, std::memcmp(a.poses.data(), b.poses.data(), a.poses.size() * sizeof(Eigen::Isometry3d)));
}

// The near-Gauss-Newton start (lambda_0 = 1e-12) must not depend on the
// file's good initial poses: from every pose disturbed by 0.2 (m, rad) per
// component the garage still reaches the minimum.
TEST(PoseGraphOptimise, ParkingGarageFromADisturbedStartReachesTheSameMinimum) {
  VANTAGE_REQUIRE_DATA(file, "posegraph/parking_garage/parking-garage.g2o");
  io::G2oGraph g = io::read_g2o(file);
  for (std::size_t i = 1; i < g.graph.T_world_node.size(); ++i)
    g.graph.T_world_node[i] = apply_increment(g.graph.T_world_node[i], random_increment(3, i, 0.2, 0.2));
  const PoseGraphResult r = optimise(g.graph);
  EXPECT_GT(r.chi2_initial / 2, 10000.0);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.chi2_final / 2, 0.6342, 0.6342e-3);
}

TEST(PoseGraphOptimise, ParkingGarageSimplicialReachesTheSameMinimum) {
  VANTAGE_REQUIRE_DATA(file, "posegraph/parking_garage/parking-garage.g2o");
  io::G2oGraph g = io::read_g2o(file);
  PoseGraphParams p;
  p.factorisation = CholmodFactorisation::simplicial;
  const PoseGraphResult r = optimise(g.graph, p);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_NEAR(r.chi2_final / 2, 0.6342, 0.6342e-3);
}

}  // namespace
}  // namespace vantage::slam
