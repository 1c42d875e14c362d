// Legacy VTK points and CSV clouds / transform lists: real files and errors.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "io/vtk/csv_cloud.hpp"
#include "io/vtk/vtk.hpp"
#include "tests/support/data.hpp"

namespace vantage::io {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(VANTAGE_BINARY_DIR) / ("vtk_test_" + name);
}
void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const VtkError& e) {
    return e.what();
  }
  return "";
}

TEST(Vtk, ReadsAsciiPointsOverSeveralLines) {
  const auto p = temp("a.vtk");
  write_text(
      p, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n1 2 3 4\n5 6\n7 8 9\nVERTICES 1 2\n");
  const auto c = read_vtk_points(p);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FLOAT_EQ(c.x[1], 4.0f);
  EXPECT_FLOAT_EQ(c.z[2], 9.0f);
}

TEST(Vtk, ReadsBigEndianBinary) {
  const auto p = temp("b.vtk");
  std::string s = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 1 float\n";
  for (float v : {1.0f, -2.0f, 0.5f}) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    for (int k = 3; k >= 0; --k) s += static_cast<char>(b[k]);
  }
  write_text(p, s);
  const auto c = read_vtk_points(p);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FLOAT_EQ(c.y[0], -2.0f);
}

TEST(Vtk, ErrorsNameFileLineAndPoint) {
  const auto p = temp("bad.vtk");
  write_text(p, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 2 float\n1 2 3\n4 x 6\n");
  std::string e = error_of([&] { read_vtk_points(p); });
  EXPECT_NE(e.find("bad.vtk"), std::string::npos) << e;
  EXPECT_NE(e.find("line 7"), std::string::npos) << e;
  EXPECT_NE(e.find("point 1 coordinate y"), std::string::npos) << e;
  write_text(p, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n1 2 3\n");
  EXPECT_NE(error_of([&] { read_vtk_points(p); }).find("1 of 3 points"), std::string::npos);
  write_text(p, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n");
  EXPECT_NE(error_of([&] { read_vtk_points(p); }).find("STRUCTURED_POINTS"), std::string::npos);
  write_text(p, "hello\n");
  EXPECT_NE(error_of([&] { read_vtk_points(p); }).find("line 1"), std::string::npos);
}

TEST(Csv, HeaderedAndBareCloudsAndErrors) {
  const auto p = temp("c.csv");
  write_text(p, "nx,x,y,z\n0, 1 , 2,3\n0,4,5,6\n");
  auto c = read_csv_cloud(p);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.x[0], 1.0f);
  EXPECT_FLOAT_EQ(c.z[1], 6.0f);
  write_text(p, "  1.0e+00  2 3\n4 5 6\n");
  c = read_csv_cloud(p);
  EXPECT_FLOAT_EQ(c.y[0], 2.0f);
  write_text(p, "1 2 3\n4 5\n");
  EXPECT_NE(error_of([&] { read_csv_cloud(p); }).find("line 2"), std::string::npos);
  write_text(p, "x,y,z\n1,2,q\n");
  const std::string e = error_of([&] { read_csv_cloud(p); });
  EXPECT_NE(e.find("field z"), std::string::npos) << e;
}

TEST(Csv, TransformListRejectsNonRigidRows) {
  const auto p = temp("t.csv");
  write_text(p, "reading, a, b\nm, 2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1\n");
  EXPECT_NE(error_of([&] { read_csv_transforms(p); }).find("not rigid"), std::string::npos);
}

TEST(Vtk, ReadsTheRealLibpointmatcherScans) {
  VANTAGE_REQUIRE_DATA(dir, "scans/libpointmatcher_outdoor");
  const auto c = read_vtk_points(dir / "cloud.00000.vtk");
  EXPECT_EQ(c.size(), 24989u);
  EXPECT_FLOAT_EQ(c.x[0], -3.79521f);
  const auto list = read_csv_transforms(dir / "carCloudList.csv");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_NEAR(list.at("car_cloud401.csv").translation().y(), 0.191433, 1e-9);
  const auto c400 = read_csv_cloud(dir / "car_cloud400.csv");
  const auto c401 = read_csv_cloud(dir / "car_cloud401.csv");
  EXPECT_GT(c400.size(), 20000u);
  EXPECT_GT(c401.size(), 20000u);
}

}  // namespace
}  // namespace vantage::io
