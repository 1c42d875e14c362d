// A simulated world: a labelled triangle mesh in an Embree 3 scene, the area
// to explore and the robot's start pose. Immutable once built, so any number of
// threads may cast rays into it at once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include <Eigen/Geometry>

#include "drivers/sim/triangle_mesh.hpp"
#include "engine/model/exploration_area.hpp"

namespace vantage::sim {

struct SurfaceHit {
  Eigen::Vector3d point;   // world frame
  Eigen::Vector3d normal;  // unit, facing the ray's origin side
  double distance_m = 0.0;
  std::uint16_t label = 0;
  std::uint32_t face = 0;  // index into mesh().faces
};

class World {
 public:
  // `label_names[k]` names surface label k where known (mesh groups, built-in
  // classes). The scene lives on `device` (retained), else on a device of its own.
  World(std::string name, TriangleMesh mesh, ExplorationArea area, Eigen::Isometry3d T_world_start,
        std::vector<std::string> label_names = {}, RTCDevice device = nullptr);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const std::string& name() const { return name_; }
  const TriangleMesh& mesh() const { return mesh_; }
  const ExplorationArea& area() const { return area_; }
  void set_area(ExplorationArea area) { area_ = std::move(area); }
  // Pose of the robot base on the ground at the start (z = ground height).
  const Eigen::Isometry3d& T_world_start() const { return T_world_start_; }
  void set_start(const Eigen::Isometry3d& T_world_start) { T_world_start_ = T_world_start; }
  const std::vector<std::string>& label_names() const { return label_names_; }
  Eigen::Vector3d min_corner() const { return lo_; }
  Eigen::Vector3d max_corner() const { return hi_; }

  // First surface along the ray (direction need not be unit), up to max_m.
  std::optional<SurfaceHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_m) const;
  // First surface straight down from (x, y, z_from): what a wheel would rest on.
  std::optional<SurfaceHit> surface_below(double x, double y, double z_from) const;
  // Every surface crossing the vertical at (x, y), top to bottom, up to
  // kMaxLayers of them (a column holding more is cut there).
  static constexpr int kMaxLayers = 64;
  std::vector<SurfaceHit> surfaces_at(double x, double y) const;

  RTCScene scene() const;

 private:
  struct Embree;
  std::string name_;
  TriangleMesh mesh_;
  ExplorationArea area_;
  Eigen::Isometry3d T_world_start_;
  std::vector<std::string> label_names_;
  Eigen::Vector3d lo_, hi_;
  std::unique_ptr<Embree> rt_;
};

// The ground a robot would stand on at (x, y): the lowest surface crossing the
// vertical there with at least `headroom_m` free above it (so the road under a
// bridge, not the deck), else the top surface. Nothing if the vertical is empty
// or holds World::kMaxLayers surfaces or more.
std::optional<SurfaceHit> ground_at(const World& world, double x, double y, double headroom_m);
// The same choice among the surfaces of one vertical, top to bottom (as
// World::surfaces_at gives them).
std::optional<SurfaceHit> ground_among(const std::vector<SurfaceHit>& layers, double headroom_m);

// Names of the built-in surface labels, index = label id (engine/model/point_buffer.hpp).
std::vector<std::string> builtin_label_names();

}  // namespace vantage::sim
