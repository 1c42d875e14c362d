// PCD reader: round trips, the real Velodyne file, and clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <lzf.h>

#include "io/pcd/pcd.hpp"
#include "tests/support/data.hpp"

namespace vantage::io {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(VANTAGE_BINARY_DIR) / ("pcd_test_" + name);
}

void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::string error_of(const std::filesystem::path& p) {
  try {
    read_pcd(p);
  } catch (const PcdError& e) {
    return e.what();
  }
  return "";
}

TEST(Pcd, RoundTripsBinaryAndAscii) {
  PointCloud c;
  c.push_back(1.5f, -2.25f, 3.0f);
  c.push_back(0.1f, 0.2f, 0.3f);
  for (PcdData d : {PcdData::binary, PcdData::ascii}) {
    const auto p = temp(d == PcdData::binary ? "rt.bin.pcd" : "rt.ascii.pcd");
    write_pcd(p, c, d);
    EXPECT_FALSE(std::filesystem::exists(p.string() + ".tmp"));
    const PcdCloud r = read_pcd(p);
    ASSERT_EQ(r.points.size(), 2u);
    EXPECT_EQ(r.points.x, c.x);
    EXPECT_EQ(r.points.y, c.y);
    EXPECT_EQ(r.points.z, c.z);
  }
}

TEST(Pcd, AsciiWithExtraFieldsAndNanDropsNonFinite) {
  const auto p = temp("extra.pcd");
  write_text(p,
             "VERSION .7\nFIELDS rgb x y z\nSIZE 4 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
             "POINTS 3\nDATA ascii\n7 1 2 3\n8 nan nan nan\n9 4 5 6\n");
  const PcdCloud r = read_pcd(p);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_FLOAT_EQ(r.points.x[1], 4.0f);
  EXPECT_FLOAT_EQ(r.points.z[0], 3.0f);
}

TEST(Pcd, ErrorsNameFileLineAndField) {
  const auto p = temp("bad.pcd");
  write_text(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n1 2 3\n4 oops 6\n");
  std::string e = error_of(p);
  EXPECT_NE(e.find("bad.pcd"), std::string::npos) << e;
  EXPECT_NE(e.find("line 8"), std::string::npos) << e;
  EXPECT_NE(e.find("field y"), std::string::npos) << e;
  EXPECT_NE(e.find("oops"), std::string::npos) << e;

  write_text(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA binary\n0123456789");
  e = error_of(p);
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("byte"), std::string::npos) << e;

  write_text(p, "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
  EXPECT_NE(error_of(p).find("SIZE"), std::string::npos);
  write_text(p, "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n");
  EXPECT_NE(error_of(p).find("x, y and z"), std::string::npos);
  write_text(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA binary_compressed\n");
  EXPECT_NE(error_of(p).find("binary_compressed"), std::string::npos);
  write_text(p, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 3\nDATA ascii\n");
  EXPECT_NE(error_of(p).find("POINTS"), std::string::npos);
  EXPECT_NE(error_of(temp("does_not_exist.pcd")).find("cannot open for reading"), std::string::npos);
}

// DATA binary_compressed as PCL writes it: u32 compressed and uncompressed
// sizes, then LZF over the fields one after the other (all x, all y, all z,
// all intensity). The decoded points are the ones written; a NaN point (an
// organized cloud's placeholder) is dropped.
TEST(Pcd, ReadsBinaryCompressedFieldByField) {
  const float x[3] = {1.5f, std::numeric_limits<float>::quiet_NaN(), -4.0f};
  const float y[3] = {-2.25f, 0.0f, 8.5f};
  const double z[3] = {3.0, 1.0, 0.125};
  const std::uint8_t intensity[3] = {7, 8, 9};
  std::string plain;
  plain.append(reinterpret_cast<const char*>(x), sizeof(x));
  plain.append(reinterpret_cast<const char*>(y), sizeof(y));
  plain.append(reinterpret_cast<const char*>(z), sizeof(z));
  plain.append(reinterpret_cast<const char*>(intensity), sizeof(intensity));
  std::string packed(plain.size() + 64, '\0');
  const unsigned n = lzf_compress(plain.data(), static_cast<unsigned>(plain.size()), packed.data(),
                                  static_cast<unsigned>(packed.size()));
  ASSERT_GT(n, 0u);
  packed.resize(n);
  const auto size_word = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string header =
      "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 8 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary_compressed\n";
  const auto p = temp("compressed.pcd");
  write_text(p, header + size_word(n) + size_word(static_cast<std::uint32_t>(plain.size())) + packed);
  const PcdCloud c = read_pcd(p);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points.x[0], 1.5f);
  EXPECT_EQ(c.points.y[0], -2.25f);
  EXPECT_EQ(c.points.z[0], 3.0f);
  EXPECT_EQ(c.points.x[1], -4.0f);
  EXPECT_EQ(c.points.y[1], 8.5f);
  EXPECT_EQ(c.points.z[1], 0.125f);

  // A wrong uncompressed size is refused, naming the byte.
  write_text(p, header + size_word(n) + size_word(static_cast<std::uint32_t>(plain.size() + 1)) + packed);
  EXPECT_NE(error_of(p).find("uncompressed size"), std::string::npos) << error_of(p);
  // LZF data cut short does not decompress to the declared size.
  write_text(p,
             header + size_word(n - 2) + size_word(static_cast<std::uint32_t>(plain.size())) + packed.substr(0, n - 2));
  EXPECT_NE(error_of(p).find("binary_compressed"), std::string::npos) << error_of(p);
}

// Every prefix of a valid file either reads or throws PcdError: never a crash
// and never another exception.
TEST(Pcd, EveryTruncationIsACleanError) {
  PointCloud c;
  for (int i = 0; i < 5; ++i) c.push_back(0.5f * i, 1.0f, -2.0f);
  for (PcdData d : {PcdData::binary, PcdData::ascii}) {
    const auto full = temp("full.pcd");
    write_pcd(full, c, d);
    std::ifstream in(full, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t errors = 0;
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const auto p = temp("cut.pcd");
      write_text(p, bytes.substr(0, n));
      try {
        const PcdCloud r = read_pcd(p);
        EXPECT_LE(r.points.size(), 5u);
      } catch (const PcdError&) {
        ++errors;
      }
    }
    EXPECT_GT(errors, bytes.size() / 2);
  }
}

TEST(Pcd, ReadsTheRealVelodyneFrame) {
  VANTAGE_REQUIRE_DATA(file, "scans/velodyne_pair/251370668.pcd");
  const PcdCloud r = read_pcd(file);
  EXPECT_EQ(r.width, 69088u);
  EXPECT_EQ(r.fields.size(), 4u);
  EXPECT_GT(r.points.size(), 60000u);
  double max_r = 0.0;
  for (std::size_t i = 0; i < r.points.size(); ++i)
    max_r = std::max(max_r, static_cast<double>(std::hypot(r.points.x[i], r.points.y[i], r.points.z[i])));
  EXPECT_GT(max_r, 20.0);
  EXPECT_LT(max_r, 150.0);
}

}  // namespace
}  // namespace vantage::io
