#include "engine/grid/occluder_scene.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "kernels/planning/occluders.hpp"

namespace vantage {
namespace {

void check(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("occluder scene: Embree error ") + std::to_string(e) + " in " + what);
}

}  // namespace

OccluderScene::OccluderScene(const GridGeometry& grid, RTCDevice device, std::uint32_t tile_cells)
    : grid_(grid), tile_cells_(std::max<std::uint32_t>(tile_cells, 1)) {
  tiles_x_ = (grid_.cols + tile_cells_ - 1) / tile_cells_;
  tiles_y_ = (grid_.rows + tile_cells_ - 1) / tile_cells_;
  if (device != nullptr) {
    rtcRetainDevice(device);
    device_ = device;
  } else {
    device_ = rtcNewDevice(nullptr);
  }
  if (device_ == nullptr) throw std::runtime_error("occluder scene: cannot create an Embree device");
  top_ = rtcNewScene(device_);
  // Rebuilt once per scan but traversed by every plan: a high-quality BVH (spatial splits).
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_HIGH);
  rtcCommitScene(top_);
  check(device_, "creating the top scene");
  const std::size_t n = static_cast<std::size_t>(tiles_x_) * tiles_y_;
  tile_geometry_.assign(n, nullptr);
  tile_tris_.assign(n, 0);
}

OccluderScene::~OccluderScene() {
  for (RTCGeometry g : tile_geometry_)
    if (g) rtcReleaseGeometry(g);
  if (top_) rtcReleaseScene(top_);
  if (device_) rtcReleaseDevice(device_);
}

void OccluderScene::build_tile(const planning::CellsView& grid, std::uint32_t tile) {
  const std::uint32_t tx = tile % tiles_x_, ty = tile / tiles_x_;
  const std::uint32_t c0 = tx * tile_cells_, r0 = ty * tile_cells_;
  const std::uint32_t c1 = std::min(grid_.cols, c0 + tile_cells_), r1 = std::min(grid_.rows, r0 + tile_cells_);
  planning::ColumnMesh mesh;
  planning::column_mesh(grid, c0, r0, c1, r1, mesh);
  ++tiles_built_;
  triangles_ -= tile_tris_[tile];
  tile_tris_[tile] = static_cast<std::uint32_t>(mesh.triangles());
  triangles_ += tile_tris_[tile];

  // Replace the tile's geometry (same id); the scene's commit refits the rest.
  if (tile_geometry_[tile] != nullptr) {
    rtcDetachGeometry(top_, tile);
    rtcReleaseGeometry(tile_geometry_[tile]);
    tile_geometry_[tile] = nullptr;
  }
  if (mesh.triangles() == 0) return;
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.xyz.size() / 3));
  auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), mesh.triangles()));
  if (v == nullptr || i == nullptr) {
    rtcReleaseGeometry(geom);
    check(device_, "allocating tile buffers");
    throw std::runtime_error("occluder scene: cannot allocate tile buffers");
  }
  std::memcpy(v, mesh.xyz.data(), mesh.xyz.size() * sizeof(float));
  std::memcpy(i, mesh.indices.data(), mesh.indices.size() * sizeof(unsigned));
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(top_, geom, tile);
  tile_geometry_[tile] = geom;
  check(device_, "building a tile");
}

void OccluderScene::update(const planning::CellsView& grid, std::span<const std::uint32_t> cells) {
  if (grid.geometry.cols != grid_.cols || grid.geometry.rows != grid_.rows)
    throw std::invalid_argument("occluder scene: grid of " + std::to_string(grid.geometry.cols) + " x " +
                                std::to_string(grid.geometry.rows) + " cells, scene built for " +
                                std::to_string(grid_.cols) + " x " + std::to_string(grid_.rows));
  std::vector<std::uint32_t> dirty;
  dirty.reserve(cells.size());
  for (const std::uint32_t cell : cells) {
    const long c = grid_.col_of(cell), r = grid_.row_of(cell);
    for (const auto& [dc, dr] : {std::pair{0L, 0L}, {1L, 0L}, {-1L, 0L}, {0L, 1L}, {0L, -1L}}) {
      const long nc = c + dc, nr = r + dr;
      if (nc < 0 || nr < 0 || nc >= static_cast<long>(grid_.cols) || nr >= static_cast<long>(grid_.rows)) continue;
      dirty.push_back(static_cast<std::uint32_t>((nr / tile_cells_) * tiles_x_ + nc / tile_cells_));
    }
  }
  std::sort(dirty.begin(), dirty.end());
  dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
  for (const std::uint32_t t : dirty) build_tile(grid, t);
  rtcCommitScene(top_);
  check(device_, "committing the top scene");
}

}  // namespace vantage
