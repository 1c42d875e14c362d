// g2o reader/writer: the real parking garage, round trip, and clear errors.
#include <gtest/gtest.h>

#include <fstream>

#include "io/g2o/g2o.hpp"
#include "tests/support/data.hpp"

namespace vantage::io {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::path(VANTAGE_BINARY_DIR) / ("g2o_test_" + name);
}
void write_text(const std::filesystem::path& p, const std::string& s) { std::ofstream(p) << s; }
std::string error_of(const std::filesystem::path& p) {
  try {
    read_g2o(p);
  } catch (const G2oError& e) {
    return e.what();
  }
  return "";
}

const char* kInfo = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 4 0 0 4 0 4";

TEST(G2o, ReadsVerticesEdgesAndFix) {
  const auto p = temp("small.g2o");
  write_text(p, std::string("VERTEX_SE3:QUAT 10 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 20 1 0 0 0 0 0.7071068 0.7071068\n"
                            "EDGE_SE3:QUAT 10 20 1 0 0 0 0 0 2") +
                    kInfo + "\nFIX 20\n");
  const G2oGraph g = read_g2o(p);
  ASSERT_EQ(g.graph.T_world_node.size(), 2u);
  ASSERT_EQ(g.graph.edges.size(), 1u);
  EXPECT_EQ(g.ids[1], 20);
  EXPECT_EQ(g.graph.fixed[1], 1);
  EXPECT_EQ(g.graph.fixed[0], 0);
  EXPECT_NEAR(g.graph.edges[0].information(3, 3), 4.0, 0);
  EXPECT_NEAR(g.graph.edges[0].T_from_to.linear().determinant(), 1.0, 1e-12);  // quaternion normalised
  EXPECT_NEAR(g.graph.T_world_node[1].linear()(1, 0), 1.0, 1e-6);
  write_g2o(temp("small_out.g2o"), g);
  const G2oGraph back = read_g2o(temp("small_out.g2o"));
  EXPECT_TRUE(back.graph.T_world_node[1].isApprox(g.graph.T_world_node[1], 1e-15));
  EXPECT_EQ(back.graph.edges[0].information, g.graph.edges[0].information);
  EXPECT_EQ(back.graph.fixed, g.graph.fixed);
}

TEST(G2o, ErrorsNameFileLineTagAndField) {
  const auto p = temp("bad.g2o");
  write_text(p, "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 0 zz 0 0 0 0 1\n");
  std::string e = error_of(p);
  EXPECT_NE(e.find("bad.g2o: line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("field y"), std::string::npos) << e;
  write_text(p, std::string("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nEDGE_SE3:QUAT 0 5 1 0 0 0 0 0 1") + kInfo + "\n");
  e = error_of(p);
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("vertex 5"), std::string::npos) << e;
  write_text(p, "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nEDGE_SE3:QUAT 0 1 1 0 0\n");
  EXPECT_NE(error_of(p).find("expected 30"), std::string::npos);
  write_text(p, "VERTEX_SE2 0 0 0 0\n");
  EXPECT_NE(error_of(p).find("unsupported tag 'VERTEX_SE2'"), std::string::npos);
  write_text(p, "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 0\n");
  EXPECT_NE(error_of(p).find("zero quaternion"), std::string::npos);
  write_text(p, "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n");
  EXPECT_NE(error_of(p).find("defined twice"), std::string::npos);
}

TEST(G2o, EveryTruncationIsACleanError) {
  const std::string text = std::string(
                               "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
                               "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1") +
                           kInfo + "\n";
  const auto p = temp("cut.g2o");
  std::size_t errors = 0;
  for (std::size_t n = 0; n < text.size(); ++n) {
    write_text(p, text.substr(0, n));
    try {
      const G2oGraph g = read_g2o(p);
      EXPECT_LE(g.graph.edges.size(), 1u);
    } catch (const G2oError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, text.size() / 2);
}

TEST(G2o, ReadsTheParkingGarage) {
  VANTAGE_REQUIRE_DATA(file, "posegraph/parking_garage/parking-garage.g2o");
  const G2oGraph g = read_g2o(file);
  EXPECT_EQ(g.graph.T_world_node.size(), 1661u);
  EXPECT_EQ(g.graph.edges.size(), 6275u);
  EXPECT_EQ(g.graph.fixed[0], 1);
  EXPECT_NEAR(g.graph.edges[0].information(3, 3), 4.00073, 1e-9);
  EXPECT_NEAR(g.graph.edges[0].information(3, 5), 0.0691425, 1e-9);
  EXPECT_NEAR(g.graph.edges[0].information(5, 3), 0.0691425, 1e-9);
}

}  // namespace
}  // namespace vantage::io
