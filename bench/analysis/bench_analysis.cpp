// Scan analysis on one full-turn 0.5 degree scan (720 profiles x 541 beams,
// ~390k points), on 2 threads: each kernel alone, then steps 1-6 together.
// Compare with the paper's Table X (2-core Core2 Duo): triangulation 122 ms,
// 3D analysis 450 ms.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/analysis/analyse_scan.hpp"
#include "kernels/analysis/interest_zones.hpp"
#include "kernels/analysis/normals_area.hpp"
#include "kernels/core/random.hpp"
#include "tests/kernels/analysis/scene.hpp"

namespace vantage {
namespace {

// Ground, walls, a deck and a block at several ranges, 12 mm range noise, 2 % dropouts.
Scan full_turn_scan() {
  using test::Plane;
  Scan scan = test::cast_scan({test::ground_plane(), Plane{{1, 0, 0}, 8.0, {-1e9, -3, -1e9}, {1e9, 4, 1e9}},
                               Plane{{0.6, 0.8, 0}, 11.0}, Plane{{0, 0, 1}, 2.5, {3, -1e9, -1e9}, {9, -4, 1e9}},
                               Plane{{-1, 0, 0}, 14.0}, Plane{{0, -1, 0}, 6.0, {-4, -1e9, -1e9}, {-2, 1e9, 1e9}}},
                              720, 541, 0.0, test::deg(0.5));
  auto& p = scan.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    if (rng::uniform(3, 1, i) < 0.02) {
      p.flags[i] = point_flag::no_return;
      p.x[i] = p.y[i] = p.z[i] = p.range[i] = 0.0f;
      continue;
    }
    const float s = 1.0f + 0.012f * static_cast<float>(rng::normal(3, 2, i)) / p.range[i];
    p.x[i] *= s, p.y[i] *= s, p.z[i] *= s, p.range[i] *= s;
  }
  return scan;
}

struct Fixture {
  Scan scan = full_turn_scan();
  AnalysisParams config;
  AnalysisWorkspace ws;
  Fixture() { analyse_scan(scan, config, ws); }  // every buffer sized and filled once
  analysis::GridMeshView grid() const {
    return analysis::GridMeshView{scan.points.rows, scan.points.cols, ws.slot_triangle};
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void two_threads(benchmark::State& state, auto&& body) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  for (auto _ : state) body();
  auto& f = fixture();
  state.counters["points"] = static_cast<double>(f.scan.points.size());
}

void BM_Triangulate(benchmark::State& state) {
  auto& f = fixture();
  auto& t = f.scan.triangles;
  analysis::TriangulateParams params = f.config.mesh;
  params.angular_step_rad = angular_step(f.scan, f.config);
  params.full_turn = f.scan.full_turn;  // 720 profiles of 0.5 deg: the last joins the first
  two_threads(state, [&] {
    analysis::count_triangles(f.scan.points.view(), f.ws.row_first, params.full_turn);
    analysis::triangulate(f.scan.points.view(), params, f.ws.row_first,
                          analysis::TriangleSpans{t.a, t.b, t.c, t.kept, f.ws.face_x, f.ws.face_y, f.ws.face_z},
                          f.ws.slot_triangle);
    benchmark::ClobberMemory();
  });
  state.counters["triangles"] = static_cast<double>(t.size());
}

void BM_NormalsArea(benchmark::State& state) {
  auto& f = fixture();
  auto& p = f.scan.points;
  two_threads(state, [&] {
    analysis::normals_and_area(p.view(), f.scan.triangles.view(),
                               analysis::FacesView{f.ws.face_x, f.ws.face_y, f.ws.face_z}, f.grid(),
                               analysis::NormalSpans{p.nx, p.ny, p.nz}, p.area);
    benchmark::ClobberMemory();
  });
}

void ground_with(benchmark::State& state, const analysis::GroundParams& params) {
  auto& f = fixture();
  auto& p = f.scan.points;
  const analysis::GroundFrame frame = ground_frame(f.scan, f.config);
  f.ws.reachable_cells.resize(analysis::reachable_ground_cells(params.reachable));
  f.ws.point_ring.resize(p.size());
  two_threads(state, [&] {
    // (2)-(4) with their reference, the walk over the reachable ground.
    const analysis::ReachableGround reachable = analysis::reachable_ground(
        p.view(), frame, params.climb_angle_rad, params.reachable, f.ws.reachable_cells, f.ws.point_ring);
    analysis::ground_probability(p.view(), p.normals(), p.area, f.scan.triangles.view(), f.grid(), frame, reachable,
                                 params, f.ws.local, p.ground);
    benchmark::ClobberMemory();
  });
}

void BM_Ground(benchmark::State& state) { ground_with(state, fixture().config.ground); }

// The baseline in the same run: h from the plane under the robot alone.
void BM_GroundPlaneOnly(benchmark::State& state) {
  analysis::GroundParams params = fixture().config.ground;
  params.reachable.on = false;
  ground_with(state, params);
}

void obstacle_with(benchmark::State& state, const analysis::ObstacleParams& params) {
  auto& f = fixture();
  auto& p = f.scan.points;
  const analysis::GroundFrame frame = ground_frame(f.scan, f.config);
  two_threads(state, [&] {
    const std::size_t side = analysis::local_ground_side(p.view(), frame, params);
    const analysis::FacesView faces{f.ws.face_x, f.ws.face_y, f.ws.face_z};
    analysis::obstacle_probability(p.view(), p.normals(), p.area, f.scan.triangles.view(), faces, f.grid(), frame,
                                   params, side, f.ws.ground_cells, f.ws.local, p.obstacle);
    benchmark::ClobberMemory();
  });
}

void BM_Obstacle(benchmark::State& state) { obstacle_with(state, fixture().config.obstacle); }

// The same without the ledge test (ObstacleParams::read_ledges), for its cost.
void BM_ObstacleWithoutLedges(benchmark::State& state) {
  analysis::ObstacleParams params = fixture().config.obstacle;
  params.read_ledges = false;
  obstacle_with(state, params);
}

void BM_Quality(benchmark::State& state) {
  auto& f = fixture();
  auto& p = f.scan.points;
  two_threads(state, [&] {
    analysis::point_quality(p.view(), p.normals(), p.area, f.config.quality, p.quality);
    benchmark::ClobberMemory();
  });
}

void BM_InterestZones(benchmark::State& state) {
  auto& f = fixture();
  auto& z = f.scan.interest_zones;
  two_threads(state, [&] {
    analysis::count_interest_zones(f.scan.triangles.view(), f.ws.zone_first);
    analysis::interest_zones(f.scan.points.view(), f.scan.triangles.view(), f.ws.zone_first,
                             analysis::InterestZoneSpans{z.cx, z.cy, z.cz, z.nx, z.ny, z.nz, z.triangle});
    benchmark::ClobberMemory();
  });
  state.counters["zones"] = static_cast<double>(z.size());
}

// The ground plane from the scan itself (AnalysisParams::estimate_ground_plane,
// off by default; serial).
void BM_GroundPlane(benchmark::State& state) {
  auto& f = fixture();
  two_threads(state, [&] {
    auto plane = analysis::estimate_ground_plane(f.scan.points.view(), f.scan.points.normals());
    benchmark::DoNotOptimize(plane);
  });
}

// Steps 1-6 as the engine runs them, buffers reused (a session's steady state).
void BM_AnalyseScan(benchmark::State& state) {
  auto& f = fixture();
  two_threads(state, [&] {
    analyse_scan(f.scan, f.config, f.ws);
    benchmark::ClobberMemory();
  });
}

// The same steps on a simulated full-turn scan of the cluttered world (Embree,
// 12 mm noise; the sky gives no returns, so fewer triangles than above).
void BM_AnalyseSimulatedScan(benchmark::State& state) {
  static const sim::World world = sim::make_builtin_world("cluttered", 1);
  static Scan scan = [] {
    sim::SimBase base(world, sim::BaseParams{}, 1);
    base.place(0.0, 0.0, 0.0);
    sim::TurretParams turret;
    turret.sweep_deg = 360.0;
    PosePrior prior;
    prior.T_world_sensor = base.T_world_sensor();
    return scan_from_raw(
        sim::simulate_sweep(world, base.T_world_sensor(), sim::LaserParams{}, sim::sweep_angles(turret), 1, 0), 0,
        prior);
  }();
  static AnalysisWorkspace ws;
  const AnalysisParams config;
  two_threads(state, [&] {
    analyse_scan(scan, config, ws);
    benchmark::ClobberMemory();
  });
  state.counters["points"] = static_cast<double>(scan.points.size());
  state.counters["triangles"] = static_cast<double>(scan.triangles.size());
}

BENCHMARK(BM_Triangulate)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_NormalsArea)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Ground)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_GroundPlaneOnly)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Obstacle)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_ObstacleWithoutLedges)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_Quality)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_InterestZones)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_GroundPlane)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_AnalyseScan)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_AnalyseSimulatedScan)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
