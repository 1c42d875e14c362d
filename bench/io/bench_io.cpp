// File format throughput: PLY encode / parse (binary and ASCII) of a scan-sized
// mesh (one half-turn sweep: 360 x 541 points with x y z, quality, scan id and
// two triangles per grid quad), the same written to disk atomically, and the
// 3DTK reader on a real scan. The readers and writers are serial; the 2-thread
// limit is set as for every vantage benchmark. bytes_per_second is per wall second.
//   bench_io --benchmark_format=json
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <filesystem>

#include "io/maps/png.hpp"
#include "io/ply/ply.hpp"
#include "io/uos/uos.hpp"
#include "kernels/core/random.hpp"

namespace {

using namespace vantage;

io::PlyMesh scan_mesh() {
  constexpr std::uint32_t rows = 360, cols = 541;
  io::PlyMesh m;
  std::vector<float> x(rows * cols), y(rows * cols), z(rows * cols), q(rows * cols);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = static_cast<float>(20 * rng::uniform(1, 0, i) - 10);
    y[i] = static_cast<float>(20 * rng::uniform(1, 1, i) - 10);
    z[i] = static_cast<float>(rng::normal(1, 2, i));
    q[i] = static_cast<float>(rng::uniform(1, 3, i));
  }
  m.add_column("x", std::move(x));
  m.add_column("y", std::move(y));
  m.add_column("z", std::move(z));
  m.add_column("quality", std::move(q));
  m.add_column("scan_id", std::vector<std::uint16_t>(rows * cols, 7));
  for (std::uint32_t r = 0; r + 1 < rows; ++r) {
    for (std::uint32_t c = 0; c + 1 < cols; ++c) {
      const std::uint32_t i = r * cols + c;
      m.faces.push_back({i, i + 1, i + cols});
      m.faces.push_back({i + 1, i + cols + 1, i + cols});
    }
  }
  return m;
}

const io::PlyMesh& mesh() {
  static const io::PlyMesh m = scan_mesh();
  return m;
}

void BM_PlyEncode(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const auto format = state.range(0) == 0 ? io::PlyFormat::binary_little_endian : io::PlyFormat::ascii;
  (void)mesh();  // built once, outside the timing
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = io::encode_ply(mesh(), format);
    bytes += s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["vertices"] = static_cast<double>(mesh().vertex_count());
  state.counters["faces"] = static_cast<double>(mesh().faces.size());
}
BENCHMARK(BM_PlyEncode)->Arg(0)->Arg(1)->ArgNames({"ascii"})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlyParse(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const auto format = state.range(0) == 0 ? io::PlyFormat::binary_little_endian : io::PlyFormat::ascii;
  const std::string s = io::encode_ply(mesh(), format);
  for (auto _ : state) {
    const io::PlyMesh m = io::parse_ply(s, "bench.ply");
    benchmark::DoNotOptimize(m.faces.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * s.size()));
}
BENCHMARK(BM_PlyParse)->Arg(0)->Arg(1)->ArgNames({"ascii"})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PlyWriteFile(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "vantage_bench_io.ply";
  (void)mesh();
  for (auto _ : state) io::write_ply(path, mesh());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(path)));
  std::filesystem::remove(path);
}
BENCHMARK(BM_PlyWriteFile)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UosRead(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const std::filesystem::path path = std::filesystem::path(VANTAGE_DATA_DIR) / "scans/3dtk_ordered/scan000.3d";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("3DTK data absent (../shared/data)");
    return;
  }
  for (auto _ : state) {
    const io::UosScan s = io::read_uos_scan(path);
    benchmark::DoNotOptimize(s.scan.points.x.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * std::filesystem::file_size(path)));
}
BENCHMARK(BM_UosRead)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PngEncodeRgb(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  io::RgbImage img(1024, 1024);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<std::uint8_t>((i / 3) % 251);
  for (auto _ : state) {
    const std::string s = io::encode_png(img);
    benchmark::DoNotOptimize(s.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1024 * 1024);
}
BENCHMARK(BM_PngEncodeRgb)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
