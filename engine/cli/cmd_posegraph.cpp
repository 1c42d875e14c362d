// vantage posegraph FILE.g2o: relaxes an SE(3) pose graph by Levenberg-
// Marquardt over CHOLMOD (kernels/slam/pose_graph.hpp) and prints chi2 before
// and after, the iterations and the time; --out writes the optimised graph.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "engine/cli/command.hpp"
#include "io/g2o/g2o.hpp"
#include "kernels/slam/pose_graph.hpp"

namespace vantage::cli {
namespace {

struct PoseGraphOptions {
  std::string file, out;
  int max_iterations = slam::PoseGraphParams{}.max_iterations;
  std::string factorisation = "supernodal";
};

static const RegisterCommand register_posegraph{
    "posegraph", [](CLI::App& app) {
      auto o = std::make_shared<PoseGraphOptions>();
      auto* cmd = app.add_subcommand("posegraph", "optimise a g2o SE(3) pose graph and print chi2 before/after");
      cmd->add_option("FILE", o->file, "g2o file with VERTEX_SE3:QUAT and EDGE_SE3:QUAT")->required();
      cmd->add_option("--out", o->out, "write the optimised graph here (g2o)");
      cmd->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iteration limit")
          ->capture_default_str()
          ->check(CLI::Range(1, 100000));
      cmd->add_option("--factorisation", o->factorisation, "CHOLMOD factorisation of the normal equations")
          ->capture_default_str()
          ->check(CLI::IsMember({"simplicial", "supernodal"}));
      return [o]() -> int {
        io::G2oGraph g;
        try {
          g = io::read_g2o(o->file);
        } catch (const io::G2oError& e) {
          std::cerr << "vantage posegraph: " << e.what() << "\n";
          return exit_bad_input;
        }
        slam::PoseGraphParams p;
        p.max_iterations = o->max_iterations;
        p.factorisation = o->factorisation == "supernodal" ? slam::CholmodFactorisation::supernodal
                                                           : slam::CholmodFactorisation::simplicial;
        const auto t0 = std::chrono::steady_clock::now();
        slam::PoseGraphResult r;
        try {
          r = slam::optimise(g.graph, p);
        } catch (const std::invalid_argument& e) {
          std::cerr << "vantage posegraph: " << o->file << ": " << e.what() << "\n";
          return exit_bad_input;
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("nodes: %zu, edges: %zu\n", g.graph.T_world_node.size(), g.graph.edges.size());
        std::printf("chi2 before: %.6f (cost 1/2 chi2: %.6f)\n", r.chi2_initial, 0.5 * r.chi2_initial);
        std::printf("chi2 after:  %.6f (cost 1/2 chi2: %.6f)\n", r.chi2_final, 0.5 * r.chi2_final);
        std::printf("iterations: %d (%d accepted), stop: %s, CHOLMOD %s, time: %.1f ms\n", r.iterations, r.accepted,
                    r.termination.c_str(), o->factorisation.c_str(), ms);
        bool finite = std::isfinite(r.chi2_final);
        for (const auto& T : g.graph.T_world_node) finite = finite && T.matrix().allFinite();
        if (!finite || !r.converged) {
          // Nothing is written: a graph that did not converge is not the optimised one.
          std::cerr << "vantage posegraph: " << o->file << ": "
                    << (finite ? "did not converge in " + std::to_string(r.iterations) + " iterations (" +
                                     r.termination + "); raise --max-iterations"
                               : std::string("the optimisation diverged (a non-finite chi2 or pose)"))
                    << (o->out.empty() ? "" : ", " + o->out + " not written") << "\n";
          return exit_bad_input;
        }
        if (!o->out.empty()) {
          try {
            io::write_g2o(o->out, g);
          } catch (const std::exception& e) {
            std::cerr << "vantage posegraph: " << e.what() << "\n";
            return exit_bad_input;
          }
        }
        return exit_ok;
      };
    }};

}  // namespace
}  // namespace vantage::cli
