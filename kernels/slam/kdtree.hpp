// Nearest neighbours over a fixed set of points: a nanoflann kd-tree (leaf
// size 10) on Eigen vectors. Built once per target; queries are read-only
// and safe from many threads. The tree keeps a pointer to the points' storage:
// the vector must outlive it and not reallocate (moving the vector is fine).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <nanoflann.hpp>

namespace vantage::slam {

class KdTree {
 public:
  explicit KdTree(const std::vector<Eigen::Vector3d>& points);

  // Index of the nearest point and its squared distance; false if none
  // within max_distance2 (or the tree is empty).
  bool nearest(const Eigen::Vector3d& q, double max_distance2, std::size_t& index, double& distance2) const;

  // Up to k nearest (closest first); returns how many were found.
  std::size_t knn(const Eigen::Vector3d& q, std::size_t k, std::size_t* indices, double* distances2) const;

  std::size_t size() const { return adaptor_.n; }

  // nanoflann's dataset interface.
  struct Adaptor {
    const Eigen::Vector3d* points = nullptr;
    std::size_t n = 0;
    std::size_t kdtree_get_point_count() const { return n; }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][static_cast<Eigen::Index>(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };

 private:
  using Index =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3, std::size_t>;
  Adaptor adaptor_;
  std::unique_ptr<Index> index_;
};

}  // namespace vantage::slam
