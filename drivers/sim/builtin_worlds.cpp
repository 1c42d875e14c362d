#include "drivers/sim/builtin_worlds.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "drivers/sim/shapes.hpp"
#include "engine/model/surface_label.hpp"
#include "kernels/core/random.hpp"

namespace vantage::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
namespace label = surface_label;
constexpr double pi = std::numbers::pi;

// Sequential draws from the counter-based RNG: one stream per world part.
struct Draw {
  std::uint64_t seed, stream, counter = 0;
  double uniform(double a, double b) { return a + (b - a) * rng::uniform(seed, stream, counter++); }
};

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Smooth value noise in [-1, 1]: random lattice values every `scale_m`, blended
// with a smoothstep weight.
double value_noise(std::uint64_t seed, std::uint64_t stream, double x, double y, double scale_m) {
  const double u = x / scale_m, v = y / scale_m;
  const double fu = std::floor(u), fv = std::floor(v);
  const auto at = [&](double i, double j) {
    const auto ki = static_cast<std::uint64_t>(static_cast<std::int64_t>(i) + (1 << 20));
    const auto kj = static_cast<std::uint64_t>(static_cast<std::int64_t>(j) + (1 << 20));
    return 2.0 * rng::uniform(seed, stream, (ki << 32) | kj) - 1.0;
  };
  const double su = smoothstep(0, 1, u - fu), sv = smoothstep(0, 1, v - fv);
  const double a = at(fu, fv), b = at(fu + 1, fv), c = at(fu, fv + 1), d = at(fu + 1, fv + 1);
  return (a + (b - a) * su) + ((c + (d - c) * su) - (a + (b - a) * su)) * sv;
}

struct Hill {
  Vector2d centre;
  double height_m, sigma_m;
  double at(double x, double y) const {
    const double d2 = (Vector2d(x, y) - centre).squaredNorm();
    return height_m * std::exp(-d2 / (2.0 * sigma_m * sigma_m));
  }
};

// Lowest and highest terrain under a footprint (corners and centre).
std::pair<double, double> ground_span(const std::function<double(double, double)>& h, const Footprint& f) {
  double lo = h(f.centre.x(), f.centre.y()), hi = lo;
  for (int k = 0; k < 4; ++k) {
    const Vector2d c = f.corner(k);
    lo = std::min(lo, h(c.x(), c.y()));
    hi = std::max(hi, h(c.x(), c.y()));
  }
  return {lo, hi};
}

// A tree: trunk (label trunk) and an irregular crown that occludes (vegetation).
void add_tree(TriangleMesh& mesh, const std::function<double(double, double)>& h, const Vector2d& at, double trunk_m,
              double crown_radius_m, std::uint64_t seed, std::uint64_t stream) {
  const double g = h(at.x(), at.y());
  add_cylinder(mesh, {at.x(), at.y(), g - 0.3}, 0.22, trunk_m + 0.3 + 0.8, 10, label::trunk);
  const Vector3d centre(at.x(), at.y(), g + trunk_m + 0.8 * crown_radius_m);
  add_ellipsoid(
      mesh, centre, {crown_radius_m, crown_radius_m, 0.85 * crown_radius_m}, 18, 10, label::vegetation,
      [=](double theta, double phi) { return 1.0 + 0.12 * value_noise(seed, stream, 3.0 * theta, 3.0 * phi, 1.0); });
}

// An irregular, half-buried rock.
void add_rock(TriangleMesh& mesh, const std::function<double(double, double)>& h, const Vector2d& at, double radius_m,
              std::uint64_t seed, std::uint64_t stream) {
  const double g = h(at.x(), at.y());
  add_ellipsoid(
      mesh, {at.x(), at.y(), g + 0.15 * radius_m}, {radius_m, 0.8 * radius_m, 0.65 * radius_m}, 12, 8, label::rock,
      [=](double theta, double phi) { return 1.0 + 0.25 * value_noise(seed, stream, 2.0 * theta, 2.0 * phi, 1.0); });
}

// Picks a point in the square [-half, half]^2 at least `clear_m` from every
// point in `taken` (each with its own radius); gives up after many tries.
struct KeepOut {
  std::vector<std::pair<Vector2d, double>> discs;
  bool free(const Vector2d& p, double r) const {
    for (const auto& [c, cr] : discs)
      if ((p - c).norm() < r + cr) return false;
    return true;
  }
  std::optional<Vector2d> place(Draw& draw, double half_m, double radius_m) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double y = draw.uniform(-half_m, half_m);  // y first: the draw order is part of the world
      const Vector2d p(draw.uniform(-half_m, half_m), y);
      if (free(p, radius_m)) {
        discs.emplace_back(p, radius_m);
        return p;
      }
    }
    return std::nullopt;
  }
};

Eigen::Isometry3d start_at_origin(double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vector3d(0, 0, z);
  return T;
}

}  // namespace

World make_simple_world(std::uint64_t seed, RTCDevice device) {
  Draw draw{seed, 0x51};
  std::vector<Hill> hills;
  for (int k = 0; k < 3; ++k)
    hills.push_back({{draw.uniform(-25, 25), draw.uniform(-25, 25)}, draw.uniform(1.5, 4.0), draw.uniform(8.0, 14.0)});
  const auto raw = [=](double x, double y) {
    double z = 0.35 * value_noise(seed, 0x52, x, y, 7.0);
    for (const auto& hl : hills) z += hl.at(x, y);
    return z;
  };
  const double z0 = raw(0, 0);
  const std::function<double(double, double)> h = [=](double x, double y) { return raw(x, y) - z0; };

  TriangleMesh mesh;
  add_heightfield(mesh, -30, -30, 0.5, 120, 120, h, label::terrain);

  // One building, about 10 x 8 x 6 m, 10-14 m from the start.
  const double b_angle = draw.uniform(0, 2 * pi), b_dist = draw.uniform(10, 14);
  Footprint house{{b_dist * std::cos(b_angle), b_dist * std::sin(b_angle)}, draw.uniform(0, pi), 5.0, 4.0};
  const auto [lo, hi] = ground_span(h, house);
  add_prism(mesh, house, lo - 0.5, hi + 6.0, true, label::building);

  // One tree on the other side of the start, 8-12 m away.
  const double t_angle = b_angle + draw.uniform(0.6 * pi, 1.4 * pi), t_dist = draw.uniform(8, 12);
  add_tree(mesh, h, {t_dist * std::cos(t_angle), t_dist * std::sin(t_angle)}, 2.5, 2.5, seed, 0x53);

  return World("simple", std::move(mesh), ExplorationArea::rectangle(-28, -28, 28, 28), start_at_origin(0.0),
               builtin_label_names(), device);
}

World make_structured_world(std::uint64_t seed, RTCDevice device) {
  Draw draw{seed, 0x61};
  const std::function<double(double, double)> h = [=](double x, double y) {
    return 0.05 * value_noise(seed, 0x62, x, y, 5.0) - 0.05 * value_noise(seed, 0x62, 0, 0, 5.0);
  };
  TriangleMesh mesh;
  add_heightfield(mesh, -40, -40, 0.5, 160, 160, h, label::terrain);

  // 3 x 3 blocks of 16 m, streets 8 m wide between and around them. The centre
  // block is an open square where the robot starts; the other eight hold 6-10
  // buildings: a block is a park (trees) when fewer, split in two when more.
  const int buildings = 6 + std::min(4, static_cast<int>(draw.uniform(0, 5)));
  std::vector<Vector2d> blocks;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i)
      if (i != 0 || j != 0) blocks.emplace_back(24.0 * i, 24.0 * j);
  const int parks = std::max(0, 8 - buildings), splits = std::max(0, buildings - 8);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Vector2d c = blocks[b];
    const int k = static_cast<int>(b);
    if (k < parks) {  // parks first (their position varies with the seed through the trees)
      const Vector2d spots[3] = {{-4, -4}, {4, -3}, {0, 4}};
      for (int t = 0; t < 3; ++t) {
        const double crown_radius = draw.uniform(1.8, 2.6), trunk_height = draw.uniform(2, 3);
        const double dy = draw.uniform(-1.5, 1.5), dx = draw.uniform(-1.5, 1.5);
        add_tree(mesh, h, c + spots[t] + Vector2d(dx, dy), trunk_height, crown_radius, seed,
                 0x63 + static_cast<std::uint64_t>(t));
      }
      continue;
    }
    const double setback = draw.uniform(1.0, 2.0);
    if (k >= 8 - splits) {
      for (int half = -1; half <= 1; half += 2) {
        Footprint f{c + Vector2d(half * 4.25, 0), 0.0, 3.75 - 0.5 * setback, 8.0 - setback};
        add_prism(mesh, f, -0.3, draw.uniform(4, 20), true, label::building);
      }
    } else {
      Footprint f{c, 0.0, 8.0 - setback, 8.0 - draw.uniform(1.0, 2.5)};
      add_prism(mesh, f, -0.3, draw.uniform(4, 20), true, label::building);
    }
  }
  return World("structured", std::move(mesh), ExplorationArea::rectangle(-38, -38, 38, 38), start_at_origin(0.0),
               builtin_label_names(), device);
}

World make_cluttered_world(std::uint64_t seed, RTCDevice device) {
  Draw draw{seed, 0x71};
  std::vector<Hill> hills;
  for (int k = 0; k < 4; ++k)
    hills.push_back({{draw.uniform(-30, 30), draw.uniform(-30, 30)}, draw.uniform(1.0, 2.5), draw.uniform(6.0, 10.0)});
  // Steep mounds (slopes well over 20 degrees) away from the start and the track.
  std::vector<Hill> mounds;
  for (int k = 0; k < 3; ++k) {
    Vector2d c;
    do {
      const double y = draw.uniform(-30, 30);
      c = Vector2d(draw.uniform(-30, 30), y);
    } while (c.norm() < 12.0 || std::abs(c.y()) < 9.0);
    mounds.push_back({c, draw.uniform(5.0, 7.0), draw.uniform(2.5, 3.5)});
  }
  // A ravine along y, 3.5 m deep with 65-degree walls; the one crossing is a bridge.
  const double ravine_x = draw.uniform(14, 16), ravine_depth = 3.5;
  const auto base = [=](double x, double y) {
    const double track = smoothstep(2.0, 4.0, std::abs(y));  // 0 on the track along y = 0
    double z = (0.1 + 0.2 * track) * value_noise(seed, 0x72, x, y, 2.0) + 0.06 * value_noise(seed, 0x73, x, y, 0.7);
    for (const auto& hl : hills) z += hl.at(x, y);
    for (const auto& m : mounds) z += m.at(x, y);
    return z;
  };
  const double z0 = base(0, 0);
  const auto ground = [=](double x, double y) { return base(x, y) - z0; };
  const std::function<double(double, double)> h = [=](double x, double y) {
    return ground(x, y) - ravine_depth * (1.0 - smoothstep(2.0, 3.6, std::abs(x - ravine_x)));
  };
  TriangleMesh mesh;
  add_heightfield(mesh, -35, -35, 0.5, 140, 140, h, label::terrain);

  // Bridge to drive over: a deck across the ravine on the track, railings, two piers.
  {
    const double x0 = ravine_x - 4.5, x1 = ravine_x + 4.5, w = 1.6, t = 0.4;
    const double z0d = ground(x0, 0) + 0.03, z1d = ground(x1, 0) + 0.03;
    std::uint32_t v[8];
    const double xs[2] = {x0, x1}, zs[2] = {z0d, z1d};
    for (int e = 0; e < 2; ++e)
      for (int s = 0; s < 2; ++s) {
        const double y = s ? w : -w;
        v[4 * e + 2 * s] = mesh.add_vertex(Vector3d(xs[e], y, zs[e]).cast<float>());
        v[4 * e + 2 * s + 1] = mesh.add_vertex(Vector3d(xs[e], y, zs[e] - t).cast<float>());
      }
    mesh.add_quad(v[0], v[4], v[6], v[2], label::bridge);  // top
    mesh.add_quad(v[1], v[3], v[7], v[5], label::bridge);  // bottom
    mesh.add_quad(v[0], v[1], v[5], v[4], label::bridge);  // -y side
    mesh.add_quad(v[2], v[6], v[7], v[3], label::bridge);  // +y side
    for (int s = -1; s <= 1; s += 2)
      for (double x = x0 + 1.0; x < x1 - 0.5; x += 1.0) {  // railing posts and a hand rail
        const double z = z0d + (z1d - z0d) * (x - x0) / (x1 - x0);
        add_prism(mesh, Footprint{{x, s * (w - 0.05)}, 0.0, 0.04, 0.04}, z, z + 1.0, false, label::bridge);
      }
    for (int s = -1; s <= 1; s += 2)
      add_prism(mesh, Footprint{{ravine_x, s * (w - 0.05)}, 0.0, 4.0, 0.04}, z0d + 0.95, 0.5 * (z0d + z1d) + 1.05, true,
                label::bridge);
    for (int s = -1; s <= 1; s += 2) {
      const double px = ravine_x + s * 1.5;
      const double zt = z0d + (z1d - z0d) * (px - x0) / (x1 - x0) - t;
      add_prism(mesh, Footprint{{px, 0}, 0.0, 0.4, 1.2}, h(px, 0) - 0.5, zt, false, label::bridge);
    }
  }
  // Bridge to pass under: a deck 3 m above the track at x ~ -12, on two piers.
  const double under_x = draw.uniform(-14, -10);
  {
    const Footprint deck{{under_x, 0}, 0.0, 1.5, 7.0};
    const auto [lo, hi] = ground_span(h, deck);
    add_prism(mesh, deck, hi + 3.0, hi + 3.5, true, label::bridge);
    for (int s = -1; s <= 1; s += 2) {
      const Footprint pier{{under_x, s * 6.4}, 0.0, 1.2, 0.4};
      add_prism(mesh, pier, lo - 0.5, hi + 3.0, false, label::bridge);
    }
  }
  // Keep the track, the bridges and the start clear of clutter.
  KeepOut keep;
  for (double x = -34; x <= 34; x += 2.0) keep.discs.emplace_back(Vector2d(x, 0), 3.5);
  keep.discs.emplace_back(Vector2d(under_x, 0), 8.0);
  for (const auto& m : mounds) keep.discs.emplace_back(m.centre, 2.0 * m.sigma_m);
  for (double y = -34; y <= 34; y += 2.0) keep.discs.emplace_back(Vector2d(ravine_x, y), 4.0);

  // A house: 8 x 6 m, walls 3.5 m, gable roof 1.5 m.
  if (auto at = keep.place(draw, 28, 6.0)) {
    const Footprint f{*at, draw.uniform(0, pi), 4.0, 3.0};
    const auto [lo, hi] = ground_span(h, f);
    add_prism(mesh, f, lo - 0.5, hi + 3.5, false, label::building);
    add_gable_roof(mesh, f, hi + 3.5, 1.5, label::building);
  }
  for (int k = 0; k < 6; ++k)
    if (auto at = keep.place(draw, 32, 3.0)) {
      const double crown_radius = draw.uniform(1.8, 2.8), trunk_height = draw.uniform(2, 3.5);
      add_tree(mesh, h, *at, trunk_height, crown_radius, seed, 0x80 + static_cast<std::uint64_t>(k));
    }
  for (int k = 0; k < 14; ++k) {
    const double r = draw.uniform(0.4, 1.5);
    if (auto at = keep.place(draw, 33, r + 0.5)) add_rock(mesh, h, *at, r, seed, 0x90 + static_cast<std::uint64_t>(k));
  }
  return World("cluttered", std::move(mesh), ExplorationArea::rectangle(-33, -33, 33, 33), start_at_origin(0.0),
               builtin_label_names(), device);
}

const std::vector<std::string>& builtin_world_names() {
  static const std::vector<std::string> names = {"simple", "structured", "cluttered"};
  return names;
}

World make_builtin_world(std::string_view name, std::uint64_t seed, RTCDevice device) {
  if (name == "simple") return make_simple_world(seed, device);
  if (name == "structured") return make_structured_world(seed, device);
  if (name == "cluttered") return make_cluttered_world(seed, device);
  throw std::invalid_argument("unknown world '" + std::string(name) +
                              "' (expected simple, structured, cluttered or a .obj/.ply file)");
}

}  // namespace vantage::sim
