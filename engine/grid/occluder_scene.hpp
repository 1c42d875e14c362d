// The Embree scene of 3.3.3's height map: explored cells as solid columns
// h_min..h_max, cut into tiles of cells. Each tile is one Embree geometry of
// the scene, so a new scan re-meshes only the tiles it touches; the commit
// then rebuilds the scene's BVH.
#pragma once

#include <embree3/rtcore.h>

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage {

class OccluderScene {
 public:
  // On `device` (retained while the scene lives); a device of its own when null.
  explicit OccluderScene(const GridGeometry& grid, RTCDevice device = nullptr, std::uint32_t tile_cells = 32);
  ~OccluderScene();
  OccluderScene(const OccluderScene&) = delete;
  OccluderScene& operator=(const OccluderScene&) = delete;

  // Rebuilds every tile holding one of `cells` or a 4-neighbour of one (side
  // faces depend on neighbours), then commits the top scene.
  void update(const planning::CellsView& grid, std::span<const std::uint32_t> cells);

  RTCScene scene() const { return top_; }
  std::size_t triangles() const { return triangles_; }
  std::size_t tiles_built() const { return tiles_built_; }  // rebuilds since construction

 private:
  void build_tile(const planning::CellsView& grid, std::uint32_t tile);

  GridGeometry grid_;
  std::uint32_t tile_cells_, tiles_x_, tiles_y_;
  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  std::vector<RTCGeometry> tile_geometry_;  // per tile; null when it has no explored cell
  std::vector<std::uint32_t> tile_tris_;
  std::size_t triangles_ = 0;
  std::size_t tiles_built_ = 0;
};

}  // namespace vantage
