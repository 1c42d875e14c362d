#include "drivers/sim/world.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "engine/model/surface_label.hpp"
#include "kernels/core/world_extent.hpp"

namespace vantage::sim {

struct World::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

void check(RTCDevice device, const std::string& what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error("world: Embree failed to " + what + " (error " + std::to_string(e) + ")");
}

}  // namespace

World::World(std::string name, TriangleMesh mesh, ExplorationArea area, Eigen::Isometry3d T_world_start,
             std::vector<std::string> label_names, RTCDevice device)
    : name_(std::move(name)),
      mesh_(std::move(mesh)),
      area_(std::move(area)),
      T_world_start_(T_world_start),
      label_names_(std::move(label_names)),
      rt_(std::make_unique<Embree>()) {
  if (mesh_.faces.empty()) throw std::invalid_argument("world " + name_ + ": the mesh has no triangles");
  if (mesh_.labels.size() != mesh_.faces.size())
    throw std::invalid_argument("world " + name_ + ": " + std::to_string(mesh_.labels.size()) + " labels for " +
                                std::to_string(mesh_.faces.size()) + " triangles");
  if (area_.polygon.size() < 3)
    throw std::invalid_argument("world " + name_ + ": the exploration area needs >= 3 corners");
  lo_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  hi_ = -lo_;
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
    const Eigen::Vector3d v = mesh_.vertices[i].cast<double>();
    if (!within_world_extent(v))
      throw std::invalid_argument("world " + name_ + ": vertex " + std::to_string(i) + " (" + std::to_string(v.x()) +
                                  ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) +
                                  ") lies beyond the world extent of ±" + std::to_string(int(kWorldExtentM)) + " m");
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
  }
  for (std::size_t f = 0; f < mesh_.faces.size(); ++f)
    for (auto i : mesh_.faces[f])
      if (i >= mesh_.vertices.size())
        throw std::invalid_argument("world " + name_ + ": triangle " + std::to_string(f) + " uses vertex " +
                                    std::to_string(i) + " of " + std::to_string(mesh_.vertices.size()));

  if (device != nullptr) rtcRetainDevice(device);
  rt_->device = device != nullptr ? device : rtcNewDevice("verbose=0");
  if (!rt_->device) throw std::runtime_error("world " + name_ + ": Embree device creation failed");
  RTCGeometry geom = rtcNewGeometry(rt_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree allocates (and pads) both buffers, so its 16-byte loads stay in bounds.
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh_.vertices.size()));
  auto* t = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                3 * sizeof(std::uint32_t), mesh_.faces.size()));
  check(rt_->device, "allocate the mesh buffers of world " + name_);
  std::memcpy(v, mesh_.vertices.data(), mesh_.vertices.size() * 3 * sizeof(float));
  std::memcpy(t, mesh_.faces.data(), mesh_.faces.size() * 3 * sizeof(std::uint32_t));
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  rt_->scene = rtcNewScene(rt_->device);
  rtcSetSceneBuildQuality(rt_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcAttachGeometryByID(rt_->scene, geom, 0);
  rtcReleaseGeometry(geom);
  rtcCommitScene(rt_->scene);
  check(rt_->device, "build the scene of world " + name_);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

RTCScene World::scene() const { return rt_->scene; }

std::optional<SurfaceHit> World::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                      double max_m) const {
  const double len = direction.norm();
  if (!(len > 0.0)) return std::nullopt;
  if (!within_world_extent(origin))  // Embree refuses such rays; the entry points keep poses inside
    throw std::invalid_argument("world " + name_ + ": a ray from (" + std::to_string(origin.x()) + ", " +
                                std::to_string(origin.y()) + ", " + std::to_string(origin.z()) +
                                ") starts beyond the world extent");
  const Eigen::Vector3d d = direction / len;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(d.x());
  rh.ray.dir_y = static_cast<float>(d.y());
  rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(max_m);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(rt_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  SurfaceHit hit;
  hit.distance_m = rh.ray.tfar;
  hit.point = origin + d * hit.distance_m;
  Eigen::Vector3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n.normalize();
  if (n.dot(d) > 0) n = -n;
  hit.normal = n;
  hit.face = rh.hit.primID;
  hit.label = mesh_.labels[rh.hit.primID];
  return hit;
}

std::optional<SurfaceHit> World::surface_below(double x, double y, double z_from) const {
  const double depth = z_from - lo_.z() + 1.0;
  if (!(depth > 0.0)) return std::nullopt;
  return cast({x, y, z_from}, {0.0, 0.0, -1.0}, depth);
}

std::vector<SurfaceHit> World::surfaces_at(double x, double y) const {
  std::vector<SurfaceHit> all;
  double z = hi_.z() + 1.0;
  for (int layer = 0; layer < kMaxLayers; ++layer) {
    auto h = surface_below(x, y, z);
    if (!h) break;
    all.push_back(*h);
    z = h->point.z() - 1e-3;  // step just past this surface
  }
  return all;
}

std::optional<SurfaceHit> ground_at(const World& world, double x, double y, double headroom_m) {
  return ground_among(world.surfaces_at(x, y), headroom_m);
}

std::optional<SurfaceHit> ground_among(const std::vector<SurfaceHit>& layers, double headroom_m) {
  // A column cut at kMaxLayers has no known lowest surface: no ground there.
  if (layers.empty() || layers.size() == static_cast<std::size_t>(World::kMaxLayers)) return std::nullopt;
  for (std::size_t k = layers.size(); k-- > 1;)
    if (layers[k - 1].point.z() - layers[k].point.z() >= headroom_m) return layers[k];
  return layers.front();
}

std::vector<std::string> builtin_label_names() {
  std::vector<std::string> names(surface_label::first_mesh_group);
  names[surface_label::none] = "none";
  names[surface_label::terrain] = "terrain";
  names[surface_label::building] = "building";
  names[surface_label::vegetation] = "vegetation";
  names[surface_label::trunk] = "trunk";
  names[surface_label::rock] = "rock";
  names[surface_label::bridge] = "bridge";
  return names;
}

}  // namespace vantage::sim
