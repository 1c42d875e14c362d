#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "io/core/atomic_file.hpp"
#include "io/ply/ply.hpp"
#include "kernels/core/random.hpp"
#include "tests/support/files.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("io_ply", name); }
using test::read_bytes;
using test::write_bytes;

// Every column type, awkward float values, and faces.
PlyMesh sample_mesh() {
  PlyMesh m;
  m.add_column<float>(
      "x", {0.0f, -0.0f, 1.0f / 3.0f, std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min()});
  m.add_column<float>("y", {1.5f, -2.25f, 1e-30f, 3.0f, -7.0f});
  m.add_column<double>("z", {0.1, std::numeric_limits<double>::lowest(), 2.0 / 3.0, 1e300, -0.0});
  m.add_column<std::uint8_t>("red", {0, 1, 127, 128, 255});
  m.add_column<std::uint16_t>("scan_id", {0, 1, 65535, 300, 7});
  m.add_column<std::int32_t>("label", {INT32_MIN, -1, 0, 1, INT32_MAX});
  m.add_column<std::uint32_t>("stamp", {0, 1, UINT32_MAX, 123456789, 42});
  m.add_column<float>(
      "quality", {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 0.5f, 0.25f, 1.0f});
  m.faces = {{0, 1, 2}, {2, 3, 4}, {4, 0, 1}};
  m.comments = {"vantage test mesh", "second comment"};
  return m;
}

// Bitwise equality, so NaN == NaN and -0 != +0.
void expect_identical(const PlyMesh& a, const PlyMesh& b) {
  ASSERT_EQ(a.vertex.size(), b.vertex.size());
  for (std::size_t i = 0; i < a.vertex.size(); ++i) {
    EXPECT_EQ(a.vertex[i].name, b.vertex[i].name);
    ASSERT_EQ(a.vertex[i].values.index(), b.vertex[i].values.index()) << a.vertex[i].name;
    std::visit(
        [&](const auto& va) {
          using V = std::decay_t<decltype(va)>;
          const V& vb = std::get<V>(b.vertex[i].values);
          ASSERT_EQ(va.size(), vb.size());
          EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(va[0]))) << "column " << a.vertex[i].name;
        },
        a.vertex[i].values);
  }
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.comments, b.comments);
}

TEST(PlyRoundTrip, BinaryIsExact) {
  const fs::path dir = scratch("binary");
  const PlyMesh m = sample_mesh();
  write_ply(dir / "m.ply", m);
  expect_identical(m, read_ply(dir / "m.ply"));
  // Only the file itself is left: the temporary was renamed.
  EXPECT_EQ(1, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(PlyRoundTrip, AsciiIsExact) {
  const fs::path dir = scratch("ascii");
  const PlyMesh m = sample_mesh();
  write_ply(dir / "m.ply", m, PlyFormat::ascii);
  expect_identical(m, read_ply(dir / "m.ply"));
  // Re-encoding what was read gives the same bytes.
  EXPECT_EQ(read_bytes(dir / "m.ply"), encode_ply(read_ply(dir / "m.ply"), PlyFormat::ascii));
}

TEST(PlyRoundTrip, EmptyAndPointCloud) {
  PlyMesh empty;
  empty.add_column<float>("x", {});
  const PlyMesh back = parse_ply(encode_ply(empty), "empty.ply");
  EXPECT_EQ(0u, back.vertex_count());
  ASSERT_EQ(1u, back.vertex.size());
  EXPECT_TRUE(back.faces.empty());

  PlyMesh cloud;
  cloud.add_column<float>("x", {1, 2});
  cloud.add_column<float>("y", {3, 4});
  cloud.add_column<float>("z", {5, 6});
  const std::string bytes = encode_ply(cloud, PlyFormat::ascii);
  EXPECT_EQ(std::string::npos, bytes.find("element face")) << "a point cloud has no face element";
  expect_identical(cloud, parse_ply(bytes, "cloud.ply"));
}

TEST(PlyHeader, IsTheStandardOne) {
  PlyMesh m;
  m.add_column<float>("x", {0, 1, 0});
  m.add_column<float>("y", {0, 0, 1});
  m.add_column<float>("z", {0, 0, 0});
  m.add_column<std::uint8_t>("red", {255, 0, 0});
  m.faces = {{0, 1, 2}};
  m.comments = {"made by vantage"};
  const std::string bytes = encode_ply(m);
  const std::string expected_header =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment made by vantage\n"
      "element vertex 3\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "element face 1\n"
      "property list uchar int vertex_indices\n"
      "end_header\n";
  ASSERT_EQ(expected_header, bytes.substr(0, expected_header.size()));
  // 3 vertices x 13 bytes + 1 face x 13 bytes.
  EXPECT_EQ(expected_header.size() + 3 * 13 + 13, bytes.size());
  const std::size_t face_at = expected_header.size() + 3 * 13;
  EXPECT_EQ(3, bytes[face_at]);
  std::int32_t second = 0;
  std::memcpy(&second, bytes.data() + face_at + 1 + 4, 4);
  EXPECT_EQ(1, second);
}

TEST(PlyRead, AcceptsAliasesWidensCharShortAndSkipsExtras) {
  const std::string text =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "obj_info from another tool\r\n"
      "element vertex 3\r\n"
      "property float32 x\r\nproperty float32 y\r\nproperty float64 z\r\n"
      "property uint8 a\r\nproperty uint16 b\r\nproperty int32 c\r\nproperty uint32 d\r\n"
      "property int8 e\r\nproperty int16 f\r\n"
      "element face 2\r\n"
      "property uchar flags\r\n"
      "property list uint8 uint32 vertex_indices\r\n"
      "property list uchar float texcoord\r\n"
      "element edge 1\r\n"
      "property int vertex1\r\nproperty int vertex2\r\n"
      "end_header\r\n"
      "1 2 3 4 5 6 7 -8 -9\r\n"
      "+1.5 -2e3 1e-3 255 65535 -2147483648 4294967295 127 32767\r\n"
      "\r\n"
      "0 0 0 0 0 0 0 0 0\r\n"
      "7 3 0 1 2 2 0.5 0.5\r\n"
      "7 4 0 1 2 1 0\r\n"
      "0 1\r\n";
  const PlyMesh m = parse_ply(text, "aliases.ply");
  EXPECT_EQ(3u, m.vertex_count());
  EXPECT_EQ(1.5f, m.column<float>("x")[1]);
  EXPECT_EQ(-2000.0f, m.column<float>("y")[1]);
  EXPECT_EQ(1e-3, m.column<double>("z")[1]);
  EXPECT_EQ(255, m.column<std::uint8_t>("a")[1]);
  EXPECT_EQ(65535, m.column<std::uint16_t>("b")[1]);
  EXPECT_EQ(INT32_MIN, m.column<std::int32_t>("c")[1]);
  EXPECT_EQ(UINT32_MAX, m.column<std::uint32_t>("d")[1]);
  EXPECT_EQ(-8, m.column<std::int32_t>("e")[0]);     // char widened to int32
  EXPECT_EQ(32767, m.column<std::int32_t>("f")[1]);  // short widened to int32
  // A triangle and a quad (split into a fan).
  const std::vector<std::array<std::uint32_t, 3>> faces = {{0, 1, 2}, {0, 1, 2}, {0, 2, 1}};
  EXPECT_EQ(faces, m.faces);
  EXPECT_THROW((void)m.column<double>("x"), PlyError);
  EXPECT_EQ((std::vector<float>{3.0f, 1e-3f, 0.0f}), m.column_as<float>("z"));  // double -> float copy
  EXPECT_THROW((void)m.column_as<float>("w"), PlyError);
  EXPECT_THROW((void)m.column<float>("nope"), PlyError);
}

// Builds a binary file byte by byte (little or big endian).
struct Bytes {
  std::string s;
  bool big = false;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
    return *this;
  }
};

TEST(PlyRead, BinaryUintIndicesAndBigEndian) {
  for (const bool big : {false, true}) {
    Bytes b;
    b.big = big;
    b.s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
          " 1.0\nelement vertex 4\nproperty float x\nproperty double y\nproperty short z\n"
          "element face 1\nproperty list ushort uint vertex_indices\nend_header\n";
    for (int i = 0; i < 4; ++i)
      b.put<float>(0.5f * i).put<double>(-1.0 * i).put<std::int16_t>(static_cast<std::int16_t>(-i));
    b.put<std::uint16_t>(4).put<std::uint32_t>(3).put<std::uint32_t>(2).put<std::uint32_t>(1).put<std::uint32_t>(0);
    const PlyMesh m = parse_ply(b.s, "uint.ply");
    EXPECT_EQ(1.5f, m.column<float>("x")[3]);
    EXPECT_EQ(-3.0, m.column<double>("y")[3]);
    EXPECT_EQ(-3, m.column<std::int32_t>("z")[3]);
    const std::vector<std::array<std::uint32_t, 3>> faces = {{3, 2, 1}, {3, 1, 0}};
    EXPECT_EQ(faces, m.faces) << (big ? "big" : "little") << " endian";
  }
}

// The error message for `bytes`, or "" when it parses.
std::string error_of(const std::string& bytes, const PlyOptions& options = {}) {
  try {
    (void)parse_ply(bytes, "bad.ply", options);
  } catch (const PlyError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& bytes, const std::vector<std::string>& parts) {
  const std::string msg = error_of(bytes);
  ASSERT_FALSE(msg.empty()) << "expected an error for:\n" << bytes.substr(0, 300);
  EXPECT_EQ(0u, msg.find("bad.ply: ")) << msg;
  for (const std::string& part : parts) EXPECT_NE(std::string::npos, msg.find(part)) << msg;
}

const std::string kAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyErrors, HeaderProblemsNameTheLine) {
  expect_error("", {"line 1", "empty"});
  expect_error("plx\nformat ascii 1.0\nend_header\n", {"line 1", "magic", "'plx'"});
  expect_error("ply\nformat ascii 2.0\nend_header\n", {"line 2", "format", "version"});
  expect_error("ply\nformat binary_middle_endian 1.0\nend_header\n", {"line 2", "format", "encoding"});
  expect_error("ply\nformat ascii 1.0\nproperty float x\nend_header\n", {"line 3", "property", "before any element"});
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\nend_header\n0\n",
               {"line 4", "unknown type", "'float16'"});
  expect_error("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", {"line 3", "element 'vertex'", "bad count"});
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
               {"line 5", "'x' declared twice"});
  expect_error("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n",
               {"line 3", "unknown header keyword", "'elemnt'"});
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", {"line 5", "end_header"});
  expect_error("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n",
               {"line 3", "element 'face'", "integer"});
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nend_header\n",
               {"line 3", "element 'vertex'", "list"});
}

TEST(PlyErrors, AsciiBodyProblemsNameTheLine) {
  // Truncated: 2 of 3 vertex rows.
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n", {"line 12", "element 'vertex'", "truncated", "3 rows"});
  // Too few values on a row, too many on a row.
  expect_error(kAsciiHead + "0 0 0\n1 0\n0 1 0\n3 0 1 2\n", {"line 11", "row 1", "property 'z'", "missing"});
  expect_error(kAsciiHead + "0 0 0\n1 0 0 9\n0 1 0\n3 0 1 2\n", {"line 11", "element 'vertex' row 1", "'9'"});
  // Bad numbers.
  expect_error(kAsciiHead + "0 0 0\n1 0x 0\n0 1 0\n3 0 1 2\n", {"line 11", "property 'y'", "bad float", "'0x'"});
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", {"line 13", "element 'face'", "bad uchar", "'300'"});
  // Index out of range, negative index, too few corners.
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
               {"line 13", "element 'face' row 0", "vertex index 3", "out of range"});
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", {"line 13", "vertex index -1"});
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", {"line 13", "2 corners"});
  // Non-finite coordinates (allowed on request, and in other columns).
  const std::string nan_body = kAsciiHead + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
  expect_error(nan_body, {"line 11", "element 'vertex' row 1 property 'y'", "non-finite"});
  EXPECT_EQ("", error_of(nan_body, PlyOptions{.allow_nonfinite_xyz = true}));
  expect_error(kAsciiHead + "0 0 0\n1 0 -inf\n0 1 0\n3 0 1 2\n", {"line 11", "property 'z'", "non-finite"});
  // Garbage after the last element.
  expect_error(kAsciiHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n5 5\n", {"line 15", "after the last element"});
}

std::string binary_triangle() {
  PlyMesh m;
  m.add_column<float>("x", {0, 1, 0});
  m.add_column<float>("y", {0, 0, 1});
  m.add_column<float>("z", {0, 0, 0});
  m.faces = {{0, 1, 2}};
  return encode_ply(m);
}

TEST(PlyErrors, BinaryBodyProblemsNameTheByte) {
  const std::string good = binary_triangle();
  const std::size_t body = good.find("end_header\n") + 11;
  ASSERT_EQ(body + 3 * 12 + 13, good.size());
  EXPECT_EQ("", error_of(good));
  // Truncated in the vertices, and in the face list.
  expect_error(good.substr(0, body + 20), {"element 'vertex'", "truncated", "byte"});
  expect_error(good.substr(0, good.size() - 2),
               {"byte " + std::to_string(body + 36 + 1), "element 'face' row 0", "truncated"});
  // Trailing garbage.
  expect_error(good + "xyz", {"byte " + std::to_string(good.size()), "3 bytes", "after the last element"});
  // Index out of range: third corner = 7.
  std::string bad_index = good;
  const std::int32_t seven = 7;
  std::memcpy(bad_index.data() + body + 36 + 1 + 8, &seven, 4);
  expect_error(bad_index, {"byte " + std::to_string(body + 36 + 9), "vertex index 7", "out of range"});
  // NaN in y of vertex 2.
  std::string nan_y = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_y.data() + body + 2 * 12 + 4, &nan, 4);
  expect_error(nan_y, {"byte " + std::to_string(body + 28), "element 'vertex' row 2 property 'y'", "non-finite"});
  EXPECT_EQ("", error_of(nan_y, PlyOptions{.allow_nonfinite_xyz = true}));
  // A count that promises far more than the file holds fails before allocating.
  std::string huge = good;
  huge.replace(huge.find("element vertex 3"), 16, "element vertex 4000000000");
  expect_error(huge, {"element 'vertex'", "truncated"});
}

TEST(PlyErrors, FileLevel) {
  const fs::path dir = scratch("file_level");
  try {
    (void)read_ply(dir / "missing.ply");
    FAIL() << "no error for a missing file";
  } catch (const PlyError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("missing.ply")) << e.what();
  }
  write_bytes(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\nq\n");
  try {
    (void)read_ply(dir / "bad.ply");
    FAIL() << "no error for a bad value";
  } catch (const PlyError& e) {
    const std::string msg = e.what();
    EXPECT_NE(std::string::npos, msg.find((dir / "bad.ply").string() + ": line 6")) << msg;
  }
}

TEST(PlyWrite, InvalidMeshesLeaveNoFile) {
  const fs::path dir = scratch("invalid");
  PlyMesh ragged;
  ragged.add_column<float>("x", {0, 1});
  ragged.add_column<float>("y", {0});
  EXPECT_THROW(write_ply(dir / "a.ply", ragged), PlyError);

  PlyMesh nan_x = sample_mesh();
  std::get<std::vector<float>>(nan_x.vertex[0].values)[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(write_ply(dir / "a.ply", nan_x), PlyError);
  // ... unless the caller allows it, then the reader must be told too.
  const PlyOptions allow{.allow_nonfinite_xyz = true};
  write_ply(dir / "nan.ply", nan_x, PlyFormat::binary_little_endian, allow);
  EXPECT_THROW((void)read_ply(dir / "nan.ply"), PlyError);
  expect_identical(nan_x, read_ply(dir / "nan.ply", allow));
  fs::remove(dir / "nan.ply");

  PlyMesh bad_face = sample_mesh();
  bad_face.faces.push_back({0, 1, 5});
  EXPECT_THROW(write_ply(dir / "a.ply", bad_face), PlyError);

  PlyMesh spaced = sample_mesh();
  spaced.vertex[3].name = "my colour";
  EXPECT_THROW(write_ply(dir / "a.ply", spaced), PlyError);

  EXPECT_EQ(0, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
  EXPECT_THROW(write_ply(dir / "no_such_folder" / "a.ply", sample_mesh()), PlyError);
}

TEST(PlyWrite, ReplacesAnExistingFileWhole) {
  const fs::path dir = scratch("replace");
  write_bytes(dir / "m.ply", "old contents");
  const PlyMesh m = sample_mesh();
  write_ply(dir / "m.ply", m, PlyFormat::ascii);
  expect_identical(m, read_ply(dir / "m.ply"));
  EXPECT_EQ(1, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// A writer that stops before commit() (an exception, a crash) leaves the old
// file untouched and no temporary behind.
TEST(AtomicFileTest, UncommittedWritesLeaveNoTrace) {
  const fs::path dir = scratch("atomic");
  {
    AtomicFile<PlyError> f(dir / "new.ply");
    f.write("half a file");
  }
  EXPECT_EQ(0, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
  write_bytes(dir / "old.ply", "old contents");
  try {
    AtomicFile<PlyError> f(dir / "old.ply");
    f.write(std::string(3u << 20, 'x'));  // past the buffer: bytes reach the temporary on disk
    EXPECT_EQ(2, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
    throw std::runtime_error("writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ("old contents", read_bytes(dir / "old.ply"));
  EXPECT_EQ(1, std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
  {
    AtomicFile<PlyError> f(dir / "old.ply");
    f.write("new");
    f.commit();
  }
  EXPECT_EQ("new", read_bytes(dir / "old.ply"));
}

// Random truncations and byte flips of valid files either parse or throw
// PlyError; nothing else escapes and nothing crashes (run under ASan/UBSan too).
TEST(PlyFuzz, TruncationsAndFlipsNeverCrash) {
  const PlyMesh m = sample_mesh();
  const std::string inputs[] = {encode_ply(m), encode_ply(m, PlyFormat::ascii), binary_triangle()};
  int parsed = 0;
  int rejected = 0;
  for (std::uint64_t which = 0; which < 3; ++which) {
    const std::string& good = inputs[which];
    for (std::uint64_t trial = 0; trial < 1500; ++trial) {
      std::string bytes = good;
      const auto pick = [&](std::uint64_t k, std::size_t n) {
        return static_cast<std::size_t>(rng::key(2024, which * 100000 + trial, k) % n);
      };
      const std::size_t flips = pick(0, 4);
      for (std::size_t f = 0; f < flips; ++f) {
        bytes[pick(1 + 2 * f, bytes.size())] = static_cast<char>(pick(2 + 2 * f, 256));
      }
      if (pick(20, 2) == 0) bytes.resize(pick(21, bytes.size() + 1));
      try {
        (void)parse_ply(bytes, "fuzz.ply");
        ++parsed;
      } catch (const PlyError&) {
        ++rejected;
      } catch (const std::exception& e) {
        ADD_FAILURE() << "input " << which << " trial " << trial << ": not a PlyError: " << e.what();
      }
    }
  }
  // Both outcomes occur (flips inside float data parse fine; header flips do not).
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace vantage::io
