// An unorganized cloud as the SLAM kernels and the cloud readers share it: x, y, z arrays (metres,
// the cloud's own frame). Organized scans pass their PointsView arrays here.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace vantage {

struct CloudView {
  std::span<const float> x, y, z;
  std::size_t size() const { return x.size(); }
};

struct PointCloud {
  std::vector<float> x, y, z;
  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n) {
    x.reserve(n);
    y.reserve(n);
    z.reserve(n);
  }
  void push_back(float px, float py, float pz) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
  }
  CloudView view() const { return CloudView{x, y, z}; }
};

}  // namespace vantage
