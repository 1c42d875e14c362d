#include <stdexcept>

#include "io/g2o/g2o.hpp"
#include "kernels/slam/pose_graph.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {

// A graph that reads is also relaxed (a few steps): the solver meets what the
// reader let through.
void g2o(std::string_view bytes) {
  io::G2oGraph g;
  try {
    g = io::parse_g2o(bytes, "fuzz.g2o");
  } catch (const io::G2oError&) {
    return;
  }
  if (g.graph.T_world_node.size() > 200) return;  // the solver's cost, not the reader's
  slam::PoseGraphParams p;
  p.max_iterations = 5;
  try {
    slam::optimise(g.graph, p);
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace vantage::fuzz

VANTAGE_FUZZ_ENTRY(vantage::fuzz::g2o)
