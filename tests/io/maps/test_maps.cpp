#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "io/maps/colour_map.hpp"
#include "io/maps/draw.hpp"
#include "io/maps/map_figure.hpp"
#include "io/maps/pgm.hpp"
#include "io/maps/png.hpp"
#include "io/maps/ros_map.hpp"
#include "kernels/core/random.hpp"
#include "tests/support/files.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("io_maps", name); }
using test::read_bytes;
using test::write_bytes;

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

void expect_parts(const std::string& msg, const std::vector<std::string>& parts) {
  ASSERT_FALSE(msg.empty()) << "expected a MapError";
  for (const std::string& p : parts) EXPECT_NE(std::string::npos, msg.find(p)) << msg;
}

GrayImage random_gray(std::uint32_t w, std::uint32_t h, std::uint64_t seed) {
  GrayImage g(w, h);
  for (std::size_t i = 0; i < g.pixels.size(); ++i) g.pixels[i] = static_cast<std::uint8_t>(rng::key(seed, 0, i));
  return g;
}

// ------------------------------------------------------------------ PGM --

TEST(Pgm, RoundTripAndStandardHeader) {
  const fs::path dir = scratch("pgm");
  const GrayImage g = random_gray(37, 11, 5);
  write_pgm(dir / "a.pgm", g, "made by vantage");
  EXPECT_EQ(1u, files_in(dir));
  const std::string bytes = read_bytes(dir / "a.pgm");
  const std::string header = "P5\n# made by vantage\n37 11\n255\n";
  ASSERT_EQ(header, bytes.substr(0, header.size()));
  EXPECT_EQ(header.size() + 37 * 11, bytes.size());
  const GrayImage back = read_pgm(dir / "a.pgm");
  EXPECT_EQ(g.width, back.width);
  EXPECT_EQ(g.height, back.height);
  EXPECT_EQ(g.pixels, back.pixels);
  // Other writers put comments anywhere in the header and use any whitespace.
  const GrayImage other = parse_pgm("P5 # c1\n2\t# c2\n 1 255\r\x07\x08", "other.pgm");
  EXPECT_EQ(2u, other.width);
  EXPECT_EQ((std::vector<std::uint8_t>{7, 8}), other.pixels);
}

TEST(Pgm, MalformedNameFileAndByte) {
  expect_parts(error_of([] { parse_pgm("P2\n1 1\n255\n0", "m.pgm"); }), {"m.pgm: byte 0", "magic"});
  expect_parts(error_of([] { parse_pgm("P5\n3 2\n255\nabc", "m.pgm"); }), {"m.pgm", "truncated", "needs 6"});
  expect_parts(error_of([] { parse_pgm("P5\n1 1\n255\nab", "m.pgm"); }), {"m.pgm: byte 12", "after the raster"});
  expect_parts(error_of([] { parse_pgm("P5\n1 1\n65535\nab", "m.pgm"); }), {"m.pgm", "maxval 65535", "8-bit"});
  expect_parts(error_of([] { parse_pgm("P5\nx 1\n255\na", "m.pgm"); }), {"m.pgm: byte 3", "width"});
  expect_parts(error_of([] { parse_pgm("P5\n1 1\n100\n\xff", "m.pgm"); }), {"m.pgm: byte 11", "exceeds maxval"});
  expect_parts(error_of([] { read_pgm("no/such/file.pgm"); }), {"no/such/file.pgm", "cannot open"});
  const fs::path dir = scratch("pgm_bad");
  GrayImage ragged(4, 4);
  ragged.pixels.pop_back();
  expect_parts(error_of([&] { write_pgm(dir / "r.pgm", ragged); }), {"r.pgm", "4 x 4", "15 pixels"});
  EXPECT_EQ(0u, files_in(dir));
}

// -------------------------------------------------------------- ROS map --

// map_server's reading of a pixel (negate 0): +1 occupied, 0 free, -1 unknown.
int map_server_reads(std::uint8_t v, const RosMapInfo& info) {
  const double p = (255.0 - v) / 255.0;
  if (p > info.occupied_thresh) return 1;
  if (p < info.free_thresh) return 0;
  return -1;
}

TEST(RosMap, TrinaryRoundTripNorthUp) {
  const fs::path dir = scratch("ros_trinary");
  OccupancyGrid g;
  g.geometry.cols = 4;
  g.geometry.rows = 3;
  g.geometry.cell_m = 0.5;
  g.geometry.origin_x = -12.25;
  g.geometry.origin_y = 3.0 / 7.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Row 0 (south): free, occupied, unknown, between the thresholds (unknown).
  g.occupancy = {0.0f, 1.0f, nan,  0.4f,   // row 0
                 0.1f, 0.9f, 0.0f, 0.0f,   // row 1
                 1.0f, 1.0f, 1.0f, 0.0f};  // row 2 (north)
  write_ros_map(dir / "navmap", g);
  EXPECT_EQ(2u, files_in(dir));
  const RosMapInfo info = read_ros_map_yaml(dir / "navmap.yaml");
  EXPECT_EQ("navmap.pgm", info.image);
  EXPECT_EQ(0.5, info.resolution);
  EXPECT_EQ(-12.25, info.origin[0]);
  EXPECT_EQ(3.0 / 7.0, info.origin[1]);  // shortest exact decimal round-trips
  EXPECT_EQ(0.0, info.origin[2]);
  EXPECT_EQ(0, info.negate);
  EXPECT_EQ(MapMode::trinary, info.mode);
  const GrayImage img = read_pgm(dir / info.image);
  ASSERT_EQ(4u, img.width);
  ASSERT_EQ(3u, img.height);
  const int expect_top[4] = {1, 1, 1, 0};       // image row 0 = grid row 2 (north)
  const int expect_bottom[4] = {0, 1, -1, -1};  // image row 2 = grid row 0 (south, at the origin)
  for (std::uint32_t x = 0; x < 4; ++x) {
    EXPECT_EQ(expect_top[x], map_server_reads(img.at(x, 0), info)) << "x " << x;
    EXPECT_EQ(expect_bottom[x], map_server_reads(img.at(x, 2), info)) << "x " << x;
  }
  EXPECT_EQ(205, img.at(2, 2));
  EXPECT_EQ(254, img.at(0, 2));
  EXPECT_EQ(0, img.at(1, 2));
}

TEST(RosMap, UnknownStaysUnknownUnderOtherThresholds) {
  const fs::path dir = scratch("ros_thresholds");
  OccupancyGrid g;
  g.geometry.cols = 3;
  g.geometry.rows = 1;
  g.occupancy = {0.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f};
  // Free up to C_nc > 0.6 (p < 0.4): map_saver's 205 (p = 0.196) would read as free.
  write_ros_map(dir / "m", g, RosMapOptions{.occupied_thresh = 0.65, .free_thresh = 0.4});
  const RosMapInfo info = read_ros_map_yaml(dir / "m.yaml");
  EXPECT_EQ(0.4, info.free_thresh);
  const GrayImage img = read_pgm(dir / "m.pgm");
  EXPECT_EQ(0, map_server_reads(img.at(0, 0), info));
  EXPECT_EQ(-1, map_server_reads(img.at(1, 0), info));
  EXPECT_EQ(1, map_server_reads(img.at(2, 0), info));
  expect_parts(error_of([&] { write_ros_map(dir / "n", g, RosMapOptions{.occupied_thresh = 1.0}); }),
               {"occupied_thresh"});
}

TEST(RosMap, ScaleModeKeepsTheProbability) {
  const fs::path dir = scratch("ros_scale");
  OccupancyGrid g;
  g.geometry.cols = 16;
  g.geometry.rows = 16;
  g.geometry.cell_m = 0.25;
  g.occupancy.resize(256);
  for (std::size_t i = 0; i < 256; ++i) g.occupancy[i] = static_cast<float>(rng::uniform(9, 0, i));
  write_ros_map(dir / "q", g, RosMapOptions{.mode = MapMode::scale});
  const RosMapInfo info = read_ros_map_yaml(dir / "q.yaml");
  EXPECT_EQ(MapMode::scale, info.mode);
  const GrayImage img = read_pgm(dir / "q.pgm");
  for (std::uint32_t row = 0; row < 16; ++row) {
    for (std::uint32_t col = 0; col < 16; ++col) {
      const double p = (255.0 - img.at(col, 15 - row)) / 255.0;
      EXPECT_NEAR(g.occupancy[row * 16 + col], p, 0.5 / 255.0 + 1e-9);
    }
  }
}

TEST(RosMap, BadInputNamesFieldAndLine) {
  const fs::path dir = scratch("ros_bad");
  OccupancyGrid g;
  g.geometry.cols = 2;
  g.geometry.rows = 2;
  g.occupancy = {0.0f, 0.5f, 1.5f, 0.0f};
  expect_parts(error_of([&] { write_ros_map(dir / "m", g); }), {"m.yaml", "col 0, row 1", "1.5", "outside [0, 1]"});
  g.occupancy = {0.0f, 0.5f, 1.0f};
  expect_parts(error_of([&] { write_ros_map(dir / "m", g); }), {"3 cells", "2 x 2"});
  g.occupancy = {0.0f, 0.5f, 1.0f, 0.0f};
  g.geometry.cell_m = 0.0;
  expect_parts(error_of([&] { write_ros_map(dir / "m", g); }), {"cell_m"});
  g.geometry.cell_m = 0.5;
  expect_parts(
      error_of([&] { write_ros_map(dir / "m", g, RosMapOptions{.occupied_thresh = 0.1, .free_thresh = 0.2}); }),
      {"thresholds"});
  EXPECT_EQ(0u, files_in(dir));

  const std::string good =
      "image: m.pgm\nresolution: 0.5\norigin: [1, 2, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  write_bytes(dir / "ok.yaml", "# comment\n" + good + "mode: trinary  # trailing comment\n");
  EXPECT_EQ(2.0, read_ros_map_yaml(dir / "ok.yaml").origin[1]);
  write_bytes(dir / "a.yaml", good + "colour: blue\n");
  expect_parts(error_of([&] { read_ros_map_yaml(dir / "a.yaml"); }), {"a.yaml: line 7", "unknown key 'colour'"});
  write_bytes(dir / "b.yaml", "image: m.pgm\nresolution: 0.5x\n");
  expect_parts(error_of([&] { read_ros_map_yaml(dir / "b.yaml"); }), {"b.yaml: line 2", "'resolution'", "'0.5x'"});
  write_bytes(dir / "c.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1, 2]\n");
  expect_parts(error_of([&] { read_ros_map_yaml(dir / "c.yaml"); }), {"c.yaml: line 3", "'origin'", "3 numbers"});
  write_bytes(dir / "d.yaml", "image: m.pgm\nresolution: 0.5\n");
  expect_parts(error_of([&] { read_ros_map_yaml(dir / "d.yaml"); }), {"d.yaml", "missing key 'origin'"});
  write_bytes(dir / "e.yaml", good + "mode: fancy\n");
  expect_parts(error_of([&] { read_ros_map_yaml(dir / "e.yaml"); }), {"e.yaml: line 7", "'mode'", "fancy"});
}

// ------------------------------------------------------------------ PNG --

TEST(Png, GrayAndRgbRoundTripThroughLibpng) {
  const fs::path dir = scratch("png");
  const GrayImage g = random_gray(33, 7, 3);
  write_png(dir / "g.png", g);
  const PngInfo gi = read_png_info(dir / "g.png");
  EXPECT_EQ(33u, gi.width);
  EXPECT_EQ(7u, gi.height);
  EXPECT_EQ(8, gi.bit_depth);
  EXPECT_EQ(0, gi.colour_type);
  const RgbImage g_back = read_png(dir / "g.png");
  ASSERT_EQ(33u * 7u * 3u, g_back.rgb.size());
  for (std::uint32_t y = 0; y < 7; ++y) {
    for (std::uint32_t x = 0; x < 33; ++x) {
      const Rgb c = g_back.at(x, y);
      ASSERT_EQ(g.at(x, y), c[0]);
      ASSERT_EQ(c[0], c[1]);
      ASSERT_EQ(c[0], c[2]);
    }
  }
  RgbImage rgb(5, 9);
  for (std::size_t i = 0; i < rgb.rgb.size(); ++i) rgb.rgb[i] = static_cast<std::uint8_t>(rng::key(4, 0, i));
  write_png(dir / "c.png", rgb);
  const PngInfo ci = read_png_info(dir / "c.png");
  EXPECT_EQ(5u, ci.width);
  EXPECT_EQ(9u, ci.height);
  EXPECT_EQ(2, ci.colour_type);
  EXPECT_EQ(3, ci.channels());
  EXPECT_EQ(rgb.rgb, read_png(dir / "c.png").rgb);
  EXPECT_EQ(2u, files_in(dir)) << "no temporary files left";
}

TEST(Png, CorruptFilesAreErrors) {
  const fs::path dir = scratch("png_bad");
  const std::string good = encode_png(random_gray(8, 8, 1));
  EXPECT_EQ(8u, parse_png_info(good, "g.png").width);
  expect_parts(error_of([&] { parse_png_info("GIF89a....", "x.png"); }), {"x.png: byte 0", "signature"});
  expect_parts(error_of([&] { parse_png_info(good.substr(0, 20), "x.png"); }), {"x.png", "truncated"});
  std::string crc = good;
  crc[17] ^= 1;  // width changes, CRC no longer matches
  expect_parts(error_of([&] { parse_png_info(crc, "x.png"); }), {"x.png: byte 29", "CRC"});
  write_bytes(dir / "t.png", good.substr(0, good.size() - 20));
  expect_parts(error_of([&] { read_png(dir / "t.png"); }), {"t.png"});
  GrayImage empty;
  expect_parts(error_of([&] { write_png(dir / "e.png", empty); }), {"e.png", "0 x 0"});
  EXPECT_EQ(1u, files_in(dir));
}

// ----------------------------------------------------------- colour map --

double delta_e(Rgb a, Rgb b) {
  const auto la = srgb_to_lab(a), lb = srgb_to_lab(b);
  return std::sqrt((la[0] - lb[0]) * (la[0] - lb[0]) + (la[1] - lb[1]) * (la[1] - lb[1]) +
                   (la[2] - lb[2]) * (la[2] - lb[2]));
}

TEST(ColourMap, CoolWarmIsOrderedAndColderIsBetter) {
  EXPECT_EQ(kWarmEnd, quality_colour(0.0));
  EXPECT_EQ(kCoolEnd, quality_colour(1.0));
  EXPECT_EQ(kNeutral, quality_colour(0.5));
  EXPECT_EQ(kWarmEnd, quality_colour(-3.0));
  EXPECT_EQ(kNeutral, quality_colour(std::nan("")));
  // Lab round trip of the anchors is exact at 8 bits.
  for (const Rgb c : {kCoolEnd, kNeutral, kWarmEnd}) EXPECT_EQ(c, lab_to_srgb(srgb_to_lab(c)));
  // Colder = better: blue grows and red falls with quality.
  for (int k = 0; k < 32; ++k) {
    const Rgb lo = quality_colour(k / 32.0), hi = quality_colour((k + 1) / 32.0);
    EXPECT_GT(hi[2] - hi[0], lo[2] - lo[0]) << "step " << k;
  }
  EXPECT_GT(quality_colour(0.9)[2], quality_colour(0.9)[0]);
  EXPECT_GT(quality_colour(0.1)[0], quality_colour(0.1)[2]);
  // Perceptually even: equal value steps are near-equal CIELAB steps on each half,
  // and lightness rises to the neutral middle, then falls.
  for (const auto& [a, b] : {std::pair{0.0, 0.5}, std::pair{0.5, 1.0}}) {
    double lo = 1e9, hi = 0;
    for (int k = 0; k < 16; ++k) {
      const double d = delta_e(quality_colour(a + (b - a) * k / 16), quality_colour(a + (b - a) * (k + 1) / 16));
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    EXPECT_LT(hi / lo, 1.3) << "half [" << a << ", " << b << "]";
  }
  EXPECT_LT(srgb_to_lab(quality_colour(0.25))[0], srgb_to_lab(quality_colour(0.45))[0]);
  EXPECT_GT(srgb_to_lab(quality_colour(0.55))[0], srgb_to_lab(quality_colour(0.75))[0]);
}

TEST(ColourMap, GridImageIsNorthUp) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> v = {0.0f, 1.0f,  // row 0, south
                                nan, 0.5f};  // row 1, north
  const RgbImage img = colourize_grid(v, 2, 2, 0.0, 1.0, {1, 2, 3});
  EXPECT_EQ(kWarmEnd, img.at(0, 1));
  EXPECT_EQ(kCoolEnd, img.at(1, 1));
  EXPECT_EQ((Rgb{1, 2, 3}), img.at(0, 0));
  EXPECT_EQ(kNeutral, img.at(1, 0));
  EXPECT_THROW(colourize_grid(v, 3, 2, 0.0, 1.0), MapError);
  EXPECT_THROW(colourize_grid(v, 2, 2, 1.0, 1.0), MapError);
}

// Truncations and byte flips of valid PGM and PNG files parse or throw MapError.
TEST(MapsFuzz, PgmAndPngHeadersNeverCrash) {
  const std::string inputs[] = {encode_pgm(random_gray(9, 5, 2), "c"), encode_png(random_gray(9, 5, 2))};
  int parsed = 0, rejected = 0;
  for (std::uint64_t which = 0; which < 2; ++which) {
    for (std::uint64_t trial = 0; trial < 2000; ++trial) {
      std::string bytes = inputs[which];
      const auto pick = [&](std::uint64_t k, std::size_t n) {
        return static_cast<std::size_t>(rng::key(91, which * 100000 + trial, k) % n);
      };
      // Flips concentrate on the header, where the parsing is.
      for (std::size_t f = 0, flips = pick(0, 4); f < flips; ++f) {
        bytes[pick(1 + 2 * f, std::min<std::size_t>(bytes.size(), 40))] = static_cast<char>(pick(2 + 2 * f, 256));
      }
      if (pick(20, 2) == 0) bytes.resize(pick(21, bytes.size() + 1));
      try {
        if (which == 0) {
          (void)parse_pgm(bytes, "fuzz.pgm");
        } else {
          (void)parse_png_info(bytes, "fuzz.png");
        }
        ++parsed;
      } catch (const MapError&) {
        ++rejected;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "input " << which << " trial " << trial << ": not a MapError: " << e.what();
      }
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

// ------------------------------------------------------------- overlays --

std::size_t count(const RgbImage& img, Rgb c) {
  std::size_t n = 0;
  for (std::uint32_t y = 0; y < img.height; ++y) {
    for (std::uint32_t x = 0; x < img.width; ++x) n += img.at(x, y) == c;
  }
  return n;
}

TEST(Draw, LinesDiscsDigitsAndGridPixels) {
  const Rgb red = {255, 0, 0}, white = {255, 255, 255};
  RgbImage img(20, 10);
  draw_line(img, 2, 3, 12, 3, red);
  EXPECT_EQ(11u, count(img, red));  // pixels 2..12 of row 3
  EXPECT_EQ(red, img.at(2, 3));
  EXPECT_EQ(red, img.at(12, 3));
  EXPECT_NE(red, img.at(13, 3));
  // Clipped and ignored input never writes outside or crashes.
  draw_line(img, -100, -100, 500, 500, white, 3);
  draw_line(img, NAN, 0, 5, 5, white);
  fill_disc(img, 1e9, 1e9, 1e9, white);
  fill_disc(img, 5, 5, -1, white);
  RgbImage disc(41, 41);
  fill_disc(disc, 20, 20, 10, white);
  EXPECT_NEAR(3.14159 * 100, static_cast<double>(count(disc, white)), 20.0);
  // "1" is 3x5: column pattern 010 110 010 010 111 -> 8 cells, 32 pixels at scale 2.
  RgbImage digits(12, 12);
  draw_digits(digits, 1, 1, "1", white, 2);
  EXPECT_EQ(32u, count(digits, white));
  EXPECT_EQ(white, digits.at(1 + 2, 1));  // top row, middle column
  EXPECT_NE(white, digits.at(1, 1));      // top row, left column is off
  // Upscaling and world -> pixel: the south-west cell is the bottom-left block.
  const RgbImage big = upscale(colourize_grid(std::vector<float>{0.0f, 1.0f, 1.0f, 1.0f}, 2, 2, 0, 1), 4);
  EXPECT_EQ(8u, big.width);
  EXPECT_EQ(kWarmEnd, big.at(1, 6));
  const GridPixels gp{.origin_x = -1.0, .origin_y = 2.0, .cell_m = 0.5, .rows = 2, .scale = 4};
  EXPECT_EQ(kWarmEnd, big.at(static_cast<std::uint32_t>(std::lround(gp.px(-0.75))),
                             static_cast<std::uint32_t>(std::lround(gp.py(2.25)))));
  EXPECT_NEAR(7.5, gp.py(2.0), 1e-12);  // the south edge is the bottom of the image
  EXPECT_NEAR(-0.5, gp.px(-1.0), 1e-12);
}

TEST(Draw, MapFigureHasPathAndNumberedScans) {
  const fs::path dir = scratch("figure");
  const GridGeometry grid{.origin_x = -10.0, .origin_y = -5.0, .cell_m = 0.5, .cols = 40, .rows = 30};
  std::vector<float> q(grid.cols * grid.rows, std::numeric_limits<float>::quiet_NaN());
  for (std::uint32_t r = 0; r < 15; ++r) {
    for (std::uint32_t c = 0; c < grid.cols; ++c) q[r * grid.cols + c] = static_cast<float>(c) / grid.cols;
  }
  const std::vector<std::array<double, 2>> path = {{-8.0, -4.0}, {0.0, -4.0}, {0.0, 8.0}};
  const std::vector<std::array<double, 2>> scans = {{-8.0, -4.0}, {0.0, 8.0}};
  const MapFigureStyle style;
  const RgbImage img = map_figure(q, grid, path, scans, style);
  ASSERT_EQ(160u, img.width);
  ASSERT_EQ(120u, img.height);
  const GridPixels gp{grid.origin_x, grid.origin_y, grid.cell_m, grid.rows, style.scale};
  auto at = [&](double x, double y) {
    return img.at(static_cast<std::uint32_t>(std::lround(gp.px(x))), static_cast<std::uint32_t>(std::lround(gp.py(y))));
  };
  EXPECT_EQ(style.path, at(-4.0, -4.0));    // on the first leg
  EXPECT_EQ(style.path, at(0.0, 2.0));      // on the second leg
  EXPECT_EQ(style.unknown, at(-8.0, 6.0));  // the unexplored north half
  EXPECT_EQ(kWarmEnd, at(-9.9, -4.9));      // quality 0 in the west, bottom-left
  EXPECT_GT(count(img, style.scan_label), 10u) << "the numbers are drawn";
  EXPECT_GT(count(img, style.scan), 50u) << "the scan discs are drawn";
  write_png(dir / "quality.png", img);
  EXPECT_EQ(160u, read_png_info(dir / "quality.png").width);
  EXPECT_THROW(map_figure(std::span<const float>(q.data(), 10), grid, path, scans), MapError);
}

}  // namespace
}  // namespace vantage::io
