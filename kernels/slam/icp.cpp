#include "kernels/slam/icp.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "kernels/core/parallel.hpp"

namespace vantage::slam {
namespace {

// Sum of one block's contributions to the normal equations.
struct Linear {
  Matrix6d H = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double weighted_r2 = 0.0;
  double weight = 0.0;
  double inlier_r2 = 0.0;
  std::size_t matches = 0;
  std::size_t inliers = 0;  // matches within the final gate
};

Linear join(const Linear& a, const Linear& c) {
  Linear s;
  s.H = a.H + c.H;
  s.b = a.b + c.b;
  s.weighted_r2 = a.weighted_r2 + c.weighted_r2;
  s.weight = a.weight + c.weight;
  s.inlier_r2 = a.inlier_r2 + c.inlier_r2;
  s.matches = a.matches + c.matches;
  s.inliers = a.inliers + c.inliers;
  return s;
}

// Point-to-plane residual r = n . (T p - q); for a left increment [dt, dw],
// d(T p) = dt + dw x (T p), so J = [n^T, ((T p) x n)^T].
Linear linearise(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const Eigen::Isometry3d& T,
                 double gate, double kernel, double final_gate, std::size_t grain) {
  const double gate2 = gate * gate;
  const double final2 = final_gate * final_gate;
  const double k2 = kernel * kernel;
  return par::reduce(
      source.size(), grain, Linear{},
      [&](std::size_t begin, std::size_t end) {
        Linear s;
        for (std::size_t i = begin; i < end; ++i) {
          const Eigen::Vector3d p = T * source[i];
          std::size_t j = 0;
          double d2 = 0.0;
          if (!target.tree->nearest(p, gate2, j, d2) || !target.normals.valid[j]) continue;
          const Eigen::Vector3d& n = target.normals.normal[j];
          const double r = n.dot(p - target.points[j]);
          // Geman-McClure: rho(r) = r^2 / (k^2 + r^2) * k^2 / 2 -> w = (k^2 / (k^2 + r^2))^2.
          const double w = std::pow(k2 / (k2 + r * r), 2);
          Vector6d J;
          J.head<3>() = n;
          J.tail<3>() = p.cross(n);
          s.H.noalias() += w * J * J.transpose();
          s.b.noalias() += w * r * J;
          s.weighted_r2 += w * r * r;
          s.weight += w;
          ++s.matches;
          if (d2 <= final2) {
            ++s.inliers;
            s.inlier_r2 += r * r;
          }
        }
        return s;
      },
      join);
}

}  // namespace

IcpTarget prepare_target(std::vector<Eigen::Vector3d> downsampled, const IcpParams& p) {
  IcpTarget t;
  t.points = std::move(downsampled);
  t.tree = std::make_unique<KdTree>(t.points);
  t.normals = estimate_normals(t.points, *t.tree, p.normals);
  return t;
}

IcpTarget prepare_target(const CloudView& target, const IcpParams& p) {
  return prepare_target(voxel_downsample(target, p.target_voxel), p);
}

IcpResult align(const CloudView& source, const IcpTarget& target, const Eigen::Isometry3d& T_target_source_init,
                const IcpParams& p) {
  return align(voxel_downsample(source, p.source_voxel), target, T_target_source_init, p);
}

IcpResult align(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target,
                const Eigen::Isometry3d& T_target_source_init, const IcpParams& p) {
  IcpResult res;
  res.T_target_source = T_target_source_init;
  res.source_points = source.size();
  if (source.empty() || target.points.empty() || !target.tree) {
    res.message =
        source.empty() ? "source has no points after downsampling" : "target has no points after downsampling";
    return res;
  }
  Eigen::Isometry3d T = T_target_source_init;
  double gate = std::max(p.initial_max_distance_m, p.final_max_distance_m);
  Linear last;
  bool last_stage = gate <= p.final_max_distance_m;
  for (int it = 0; it < p.max_iterations; ++it) {
    last = linearise(source, target, T, gate, p.kernel_ratio * gate, p.final_max_distance_m, p.grain);
    res.iterations = it + 1;
    if (last.matches < std::max<std::size_t>(p.min_correspondences, 6)) {
      res.message = "only " + std::to_string(last.matches) + " correspondences within " + std::to_string(gate) + " m";
      break;
    }
    // Gauss-Newton step: H d = -b, solved by Cholesky (LDLT for safety).
    const Vector6d d = last.H.ldlt().solve(-last.b);
    if (!d.allFinite()) {
      res.message = "degenerate normal equations";
      break;
    }
    T = left_increment(d, T);
    const bool settled =
        d.head<3>().norm() < p.translation_tolerance_m && d.tail<3>().norm() < p.rotation_tolerance_rad;
    if (settled) {
      if (last_stage) {
        res.converged = true;
        break;
      }
      gate = std::max(0.5 * gate, p.final_max_distance_m);
      last_stage = gate <= p.final_max_distance_m;
    }
  }
  res.T_target_source = T;
  // Final statistics at the final gate and pose.
  last = linearise(source, target, T, p.final_max_distance_m, p.kernel_ratio * p.final_max_distance_m,
                   p.final_max_distance_m, p.grain);
  res.correspondences = last.inliers;
  res.fitness = static_cast<double>(last.inliers) / static_cast<double>(source.size());
  res.rmse_m = last.inliers > 0 ? std::sqrt(last.inlier_r2 / static_cast<double>(last.inliers)) : 0.0;
  const double sigma2 = last.weight > 0.0 ? last.weighted_r2 / last.weight : 0.0;
  res.information = sigma2 > 0.0 ? Matrix6d(last.H / sigma2) : Matrix6d(last.H);
  if (res.message.empty()) {
    if (!res.converged) {
      res.message = "did not converge in " + std::to_string(p.max_iterations) + " iterations";
    } else if (res.correspondences < p.min_correspondences) {
      res.message = "only " + std::to_string(res.correspondences) + " inlier correspondences";
    } else if (res.fitness < p.min_fitness) {
      res.message = "fitness " + std::to_string(res.fitness) + " below " + std::to_string(p.min_fitness);
    }
  }
  res.success = res.converged && res.message.empty();
  return res;
}

}  // namespace vantage::slam
