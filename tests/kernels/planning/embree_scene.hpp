// An Embree scene holding the column mesh of a hand grid, for the tests.
#pragma once

#include <embree3/rtcore.h>

#include <cstring>

#include "kernels/planning/occluders.hpp"

namespace vantage::planning::test {

struct ColumnScene {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  std::size_t triangles = 0;

  explicit ColumnScene(const CellsView& g) {
    ColumnMesh m;
    column_mesh(g, 0, 0, g.geometry.cols, g.geometry.rows, m);
    triangles = m.triangles();
    if (triangles > 0) {
      RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), m.xyz.size() / 3));
      auto* i = static_cast<unsigned*>(
          rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
      std::memcpy(v, m.xyz.data(), m.xyz.size() * sizeof(float));
      std::memcpy(i, m.indices.data(), m.indices.size() * sizeof(unsigned));
      rtcCommitGeometry(geom);
      rtcAttachGeometry(scene, geom);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
  }
  ~ColumnScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  ColumnScene(const ColumnScene&) = delete;
  ColumnScene& operator=(const ColumnScene&) = delete;
};

}  // namespace vantage::planning::test
