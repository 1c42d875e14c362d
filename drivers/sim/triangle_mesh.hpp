// A labelled triangle soup: the geometry a simulated world is made of, before
// it becomes an Embree scene. One surface label per triangle.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;            // world frame, metres
  std::vector<std::array<std::uint32_t, 3>> faces;  // indices into vertices
  std::vector<std::uint16_t> labels;                // surface_label per face

  std::size_t size() const { return faces.size(); }

  std::uint32_t add_vertex(const Eigen::Vector3f& v) {
    vertices.push_back(v);
    return static_cast<std::uint32_t>(vertices.size() - 1);
  }
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint16_t label) {
    faces.push_back({a, b, c});
    labels.push_back(label);
  }
  // Quad a-b-c-d (in order around its edge) as two triangles.
  void add_quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint16_t label) {
    add_triangle(a, b, c, label);
    add_triangle(a, c, d, label);
  }
  void append(const TriangleMesh& other) {
    const auto offset = static_cast<std::uint32_t>(vertices.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    for (const auto& f : other.faces) faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
    labels.insert(labels.end(), other.labels.begin(), other.labels.end());
  }
};

}  // namespace vantage::sim
