#include "engine/registration/scan_registration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vantage {
namespace {

CloudView cloud_of(const Scan& s) { return CloudView{s.points.x, s.points.y, s.points.z}; }

// Information of the relative prior between two stops, from their 1-sigma
// uncertainties (used only without absolute priors, when ICP finds no edge,
// to keep the graph connected).
Matrix6d prior_information(const PosePrior& a, const PosePrior& b) {
  Vector6d var;
  var << a.sigma_xy_m * a.sigma_xy_m + b.sigma_xy_m * b.sigma_xy_m,
      a.sigma_xy_m * a.sigma_xy_m + b.sigma_xy_m * b.sigma_xy_m, a.sigma_z_m * a.sigma_z_m + b.sigma_z_m * b.sigma_z_m,
      2 * a.sigma_roll_pitch_rad * a.sigma_roll_pitch_rad + 2 * b.sigma_roll_pitch_rad * b.sigma_roll_pitch_rad,
      2 * a.sigma_roll_pitch_rad * a.sigma_roll_pitch_rad + 2 * b.sigma_roll_pitch_rad * b.sigma_roll_pitch_rad,
      a.sigma_yaw_rad * a.sigma_yaw_rad + b.sigma_yaw_rad * b.sigma_yaw_rad;
  return var.cwiseMax(1e-12).cwiseInverse().asDiagonal();
}

// Whether T_world_candidate stays within n sigma of the prior-based start, in
// x/y and yaw, with the relative prior's sigma of the two stops a and b.
bool consistent_with_prior(const Eigen::Isometry3d& T_world_candidate, const Eigen::Isometry3d& T_world_init,
                           const PosePrior& a, const PosePrior& b, double n) {
  if (n <= 0.0) return true;
  const Eigen::Isometry3d delta = T_world_init.inverse() * T_world_candidate;
  const double sigma_xy = std::hypot(a.sigma_xy_m, b.sigma_xy_m);
  const double sigma_yaw = std::hypot(a.sigma_yaw_rad, b.sigma_yaw_rad);
  const Eigen::Vector3d x_axis = delta.linear().col(0);
  const double yaw = std::atan2(x_axis.y(), x_axis.x());
  return delta.translation().head<2>().norm() <= n * sigma_xy && std::abs(yaw) <= n * sigma_yaw;
}

// Absolute prior of scan k from its localization prior: x/y and yaw with the
// prior's sigma, z with its sigma_z, roll and pitch no tighter than the floor.
NodePrior absolute_prior(std::uint32_t k, const PosePrior& p, double roll_pitch_floor_rad) {
  const double rp = std::max(p.sigma_roll_pitch_rad, roll_pitch_floor_rad);
  Vector6d sigma;
  sigma << p.sigma_xy_m, p.sigma_xy_m, p.sigma_z_m, rp, rp, p.sigma_yaw_rad;
  return NodePrior{k, p.T_world_sensor, sigma.cwiseAbs2().cwiseMax(1e-12).cwiseInverse().asDiagonal()};
}

}  // namespace

Matrix6d edge_information_from_icp(const Eigen::Isometry3d& T_target_source, const Matrix6d& icp_information) {
  // r = A d with d = [dt, dw] the ICP increment: r_t = dt - [t]x dw, r_w = dw.
  // Information in r: A^-T H A^-1, A^-1 = [[I, [t]x], [0, I]].
  Matrix6d Ainv = Matrix6d::Identity();
  Ainv.block<3, 3>(0, 3) = slam::skew(T_target_source.translation());
  Matrix6d info = Ainv.transpose() * icp_information * Ainv;
  return 0.5 * (info + info.transpose());
}

ScanRegistrar::ScanRegistrar(RegistrationParams params) : params_(std::move(params)) {}

RegistrationReport ScanRegistrar::add(std::vector<Scan>& scans) {
  if (scans.empty()) throw std::invalid_argument("ScanRegistrar::add: no scans");
  const std::uint32_t k = static_cast<std::uint32_t>(scans.size() - 1);
  if (graph_.T_world_node.size() != k)
    throw std::invalid_argument("ScanRegistrar::add: scan " + std::to_string(k) + " arrives after " +
                                std::to_string(graph_.T_world_node.size()) + " registered scans");
  // All work goes into locals and a copy of the graph; the members and the
  // scans change only at the end, by moves and assignments that cannot throw.
  RegistrationReport rep;
  rep.scan = k;
  const Scan& s = scans[k];
  std::vector<Eigen::Vector3d> source = slam::voxel_downsample(cloud_of(s), params_.icp.source_voxel);
  slam::IcpTarget target = slam::prepare_target(cloud_of(s), params_.icp);
  sources_.reserve(k + 1);  // so the final push_backs do not reallocate
  targets_.reserve(k + 1);
  PoseGraph next = graph_;
  if (params_.absolute_priors) next.priors.push_back(absolute_prior(k, s.prior, params_.prior_roll_pitch_sigma_rad));

  Eigen::Isometry3d T_world_k = s.prior.T_world_sensor;
  if (k == 0) {
    next.T_world_node.push_back(T_world_k);
    next.fixed.push_back(params_.absolute_priors ? 0 : 1);
    rep.registered = true;
  } else {
    // Start: the new prior moved by the previous scan's correction, the
    // rotation turning the orientation only. The fixes are in the world frame,
    // so their step is too: turned by a heading correction of 2 degrees a
    // 38 m step would start the scan 1.3 m off.
    const Scan& prev = scans[k - 1];
    const Eigen::Isometry3d& P_prev = prev.prior.T_world_sensor;
    const Eigen::Isometry3d T_prev_k = P_prev.inverse() * s.prior.T_world_sensor;
    const Eigen::Isometry3d correction = graph_.T_world_node[k - 1] * P_prev.inverse();
    Eigen::Isometry3d T_world_init = s.prior.T_world_sensor;
    T_world_init.linear() = correction.linear() * s.prior.T_world_sensor.linear();
    T_world_init.translation() += graph_.T_world_node[k - 1].translation() - P_prev.translation();
    T_world_k = T_world_init;
    bool placed = false;
    for (const std::uint32_t j : candidates(T_world_init, k)) {
      const Eigen::Isometry3d T_j_init = graph_.T_world_node[j].inverse() * T_world_k;
      slam::IcpResult r = slam::align(source, targets_[j], T_j_init, params_.icp);
      ++rep.attempts;
      const bool loop = params_.loop_closure && k - j >= params_.loop_min_gap;
      if (!r.success || r.fitness < (loop ? params_.loop_min_fitness : params_.min_fitness)) continue;
      if (!consistent_with_prior(graph_.T_world_node[j] * r.T_target_source, T_world_init, prev.prior, s.prior,
                                 params_.max_prior_sigmas))
        continue;
      if (!placed) {  // the first kept edge places the scan
        T_world_k = graph_.T_world_node[j] * r.T_target_source;
        placed = true;
      }
      rep.edges.push_back(RegistrationEdge{j, k, loop, r});
    }
    next.T_world_node.push_back(T_world_k);
    next.fixed.push_back(0);
    for (const auto& e : rep.edges)
      next.edges.push_back(PoseEdge{e.from, e.to, e.icp.T_target_source,
                                    edge_information_from_icp(e.icp.T_target_source, e.icp.information)});
    // No overlap found: without absolute priors the prior's relative motion
    // keeps the graph connected. With them it would count both fixes twice
    // (it is their difference), and its x/y sigma leaves out the heading
    // error that turns the whole step (2 degrees on 38 m: 1.3 m).
    if (rep.edges.empty() && !params_.absolute_priors)
      next.edges.push_back(PoseEdge{k - 1, k, T_prev_k, prior_information(prev.prior, s.prior)});
    rep.registered = !rep.edges.empty();
    rep.loop_closed = std::any_of(rep.edges.begin(), rep.edges.end(), [](const auto& e) { return e.loop; });
  }
  // Relax on a loop closure and, with absolute priors, after every scan (or
  // only when the prior alone placed it); otherwise only check the new graph.
  const bool relax = rep.loop_closed || (params_.absolute_priors && (params_.relax_every_scan || !rep.registered));
  if (relax)
    rep.relaxation = slam::optimise(next, params_.graph);
  else
    slam::validate(next);

  // Commit: nothing below throws.
  sources_.push_back(std::move(source));
  targets_.push_back(std::move(target));
  graph_ = std::move(next);
  if (relax)
    for (std::uint32_t j = 0; j <= k; ++j) scans[j].T_world_scan = graph_.T_world_node[j];
  else
    scans[k].T_world_scan = T_world_k;
  return rep;
}

// Closest previous scans by pose distance to T_world_init (ties: the more
// recent first), at most max_neighbours, always including scan k-1.
std::vector<std::uint32_t> ScanRegistrar::candidates(const Eigen::Isometry3d& T_world_init, std::uint32_t k) const {
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t j = 0; j < k; ++j) {
    const double d = (graph_.T_world_node[j].translation() - T_world_init.translation()).norm();
    if (d <= params_.neighbour_radius_m || j + 1 == k) near.emplace_back(d, j);
  }
  std::sort(near.begin(), near.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : a.second > b.second; });
  if (near.size() > params_.max_neighbours) near.resize(params_.max_neighbours);
  if (std::none_of(near.begin(), near.end(), [&](const auto& n) { return n.second + 1 == k; }))
    near.back() = {0.0, k - 1};
  std::vector<std::uint32_t> out;
  for (const auto& n : near) out.push_back(n.second);
  return out;
}

}  // namespace vantage
