#include "kernels/slam/normals.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>

#include "kernels/core/parallel.hpp"

namespace vantage::slam {

Normals estimate_normals(const std::vector<Eigen::Vector3d>& points, const KdTree& tree, const NormalParams& p) {
  Normals out;
  out.normal.assign(points.size(), Eigen::Vector3d::Zero());
  out.valid.assign(points.size(), 0);
  const std::size_t k = static_cast<std::size_t>(std::max(p.neighbours, 3));
  const double r2 = p.max_radius_m * p.max_radius_m;
  par::for_blocks(points.size(), p.grain, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx(k);
    std::vector<double> d2(k);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t found = tree.knn(points[i], k, idx.data(), d2.data());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::size_t m = 0;
      for (std::size_t j = 0; j < found; ++j) {
        if (d2[j] > r2) break;
        mean += points[idx[j]];
        ++m;
      }
      if (m < 3) continue;
      mean /= static_cast<double>(m);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < m; ++j) {
        const Eigen::Vector3d d = points[idx[j]] - mean;
        cov.noalias() += d * d.transpose();
      }
      cov /= static_cast<double>(m);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);
      const Eigen::Vector3d l = eig.eigenvalues();  // ascending
      if (!(l(2) > 0.0) || (l(1) - l(0)) / l(2) < p.min_planarity) continue;
      out.normal[i] = eig.eigenvectors().col(0).normalized();
      out.valid[i] = 1;
    }
  });
  return out;
}

}  // namespace vantage::slam
