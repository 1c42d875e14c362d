#include "kernels/slam/kdtree.hpp"

namespace vantage::slam {

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points) : adaptor_{points.data(), points.size()} {
  index_ = std::make_unique<Index>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (adaptor_.n > 0) index_->buildIndex();
}

bool KdTree::nearest(const Eigen::Vector3d& q, double max_distance2, std::size_t& index, double& distance2) const {
  if (adaptor_.n == 0) return false;
  std::size_t i = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&i, &d2);
  index_->findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (result.size() == 0 || d2 > max_distance2) return false;
  index = i;
  distance2 = d2;
  return true;
}

std::size_t KdTree::knn(const Eigen::Vector3d& q, std::size_t k, std::size_t* indices, double* distances2) const {
  if (adaptor_.n == 0 || k == 0) return 0;
  nanoflann::KNNResultSet<double, std::size_t> result(k);
  result.init(indices, distances2);
  index_->findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.size();
}

}  // namespace vantage::slam
