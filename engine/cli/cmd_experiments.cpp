// vantage experiments: the paper's simulated experiments (4.2) on our three
// worlds, written as Markdown in the layout of Tables III, V and VII with the
// paper's numbers beside ours, plus the stage times in the layout of Table X.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "engine/cli/command.hpp"
#include "engine/cli/explore_run.hpp"
#include "engine/model/run_record.hpp"
#include "io/core/files.hpp"

namespace vantage::cli {

namespace {

struct Experiment {
  const char* world;
  const char* label;  // row name, as the paper's table
  const char* planner;
  const char* weights;  // empty: planner default
  // The paper's result (Tables III, V, VII); scans < 0: not in the paper.
  double paper_distance_m, paper_quality, paper_coverage_pct;
  int paper_scans;
};

// Tables II, IV and VI give the weights; III, V and VII the results.
const Experiment kExperiments[] = {
    {"simple", "Exp. I", "nbv", "0.43,0.35,0.22,0.09", 106, 0.6846, 92.5, 12},
    {"simple", "Exp. II", "nbv", "0.65,0.25,0.10,0.09", 107, 0.6904, 94.1, 10},
    {"simple", "Exp. III", "nbv", "0.36,0.5,0.14,0.09", 128, 0.7503, 93.6, 13},
    {"simple", "Greedy", "greedy", "", 116, 0.5013, 91.4, 8},
    {"simple", "Frontier", "frontier", "", 0, 0, 0, -1},
    {"structured", "Exp. I", "nbv", "0.2,0.55,0.25,0.09", 352, 0.6813, 95.0, 43},
    {"structured", "Exp. II", "nbv", "0.65,0.25,0.10,0.09", 397, 0.726, 94.8, 39},
    {"cluttered", "Exp. I", "nbv", "0.40,0.35,0.25,0.125", 424, 0.7813, 88.0, 60},
    {"cluttered", "Exp. II", "nbv", "0.65,0.3,0.05,0.08", 290, 0.6013, 80.0, 46},
};

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string table_name(const std::string& world) {
  if (world == "simple") return "Table III (simple world, weights of Table II)";
  if (world == "structured") return "Table V (structured world, weights of Table IV)";
  return "Table VII (cluttered world, weights of Table VI)";
}

std::string tables(const std::vector<std::pair<const Experiment*, RunRecord>>& runs, std::uint64_t seed) {
  std::ostringstream md;
  md << "# vantage experiments (paper 4.2)\n\n"
     << "Seed " << seed << ". Ours: travel distance, quality score (mean over covered cells of the mean\n"
     << "per-point AP), coverage of the exploration area, scans; the paper's numbers in brackets.\n";
  std::string world;
  for (const auto& [e, run] : runs) {
    if (world != e->world) {
      world = e->world;
      md << "\n## " << table_name(world) << "\n\n"
         << "| | Travel Distance | Quality Score | Coverage | Scans | stopped by |\n|---|---|---|---|---|---|\n";
    }
    md << "| " << e->label << " | " << fixed(run.distance_m, 0) << " m";
    if (e->paper_scans >= 0) md << " (" << fixed(e->paper_distance_m, 0) << " m)";
    md << " | " << fixed(run.quality, 4);
    if (e->paper_scans >= 0) md << " (" << fixed(e->paper_quality, 4) << ")";
    md << " | " << fixed(100.0 * run.coverage, 1) << " %";
    if (e->paper_scans >= 0) md << " (" << fixed(e->paper_coverage_pct, 1) << " %)";
    md << " | " << run.scans.size();
    if (e->paper_scans >= 0) md << " (" << e->paper_scans << ")";
    md << " | " << to_string(run.stop_reason) << " |\n";
  }
  StageTimes m;
  for (const auto& [e, run] : runs)
    for (const auto& s : run.scans) {
      m.mesh_s = std::max(m.mesh_s, s.time.mesh_s);
      m.register_s = std::max(m.register_s, s.time.register_s);
      m.analyse_s = std::max(m.analyse_s, s.time.analyse_s + s.time.project_s + s.time.navmap_s);
      m.plan_s = std::max(m.plan_s, s.time.plan_s);
      m.scan_s = std::max(m.scan_s, s.time.mesh_s + s.time.register_s + s.time.analyse_s + s.time.project_s +
                                        s.time.navmap_s + s.time.plan_s);
    }
  md << "\n## Table X: maximum processing time per stage over all runs\n\n"
     << "| Process | ours | paper (3 GHz Core2 Duo) |\n|---|---|---|\n"
     << "| Model Triangulation (points) | " << fixed(1e3 * m.mesh_s, 0) << " ms | 122 ms |\n"
     << "| 6D SLAM | " << fixed(1e3 * m.register_s, 0) << " ms | 8,492 ms |\n"
     << "| 3D Analysis (mesh, F, B, AP, zones, projection) | " << fixed(1e3 * m.analyse_s, 0) << " ms | 450 ms |\n"
     << "| Target Evaluation | " << fixed(1e3 * m.plan_s, 0) << " ms | 15,334 ms |\n"
     << "| Maximum Total Time | " << fixed(1e3 * m.scan_s, 0) << " ms | 24,398 ms |\n";
  return md.str();
}

const RegisterCommand experiments_command{
    "experiments", [](CLI::App& app) {
      auto* cmd =
          app.add_subcommand("experiments", "run the paper's simulated experiments (4.2) and write their tables");
      auto out = std::make_shared<std::filesystem::path>();
      auto seed = std::make_shared<std::uint64_t>(1);
      auto threads = std::make_shared<int>(2);
      auto max_scans = std::make_shared<std::int64_t>(60);
      auto only = std::make_shared<std::string>();
      auto config_file = std::make_shared<std::string>();
      cmd->add_option("--out", *out, "output folder: experiments.md and one folder per run")->required();
      cmd->add_option("--seed", *seed, "seed of every run")->check(seed_validator);
      cmd->add_option("--threads", *threads, "worker threads (0: all cores)")->check(threads_range);
      cmd->add_option("--max-scans", *max_scans, "scan budget per run");
      cmd->add_option("--world", *only, "run only this world's experiments");
      cmd->add_option("--config", *config_file, "TOML configuration for every run");
      return [=]() -> int {
        std::vector<std::pair<ExploreOptions, Settings>> plans;
        std::vector<const Experiment*> chosen;
        try {
          for (const Experiment& e : kExperiments) {
            if (!only->empty() && *only != e.world) continue;
            ExploreOptions o;
            o.world = e.world;
            o.planner = e.planner;
            o.weights = e.weights;
            o.config_file = *config_file;
            o.seed = *seed;
            o.max_scans = *max_scans;
            o.progress = false;
            o.write_model = false;
            std::string dir = std::string(e.world) + "_" + e.label;
            std::replace(dir.begin(), dir.end(), ' ', '_');
            dir.erase(std::remove(dir.begin(), dir.end(), '.'), dir.end());
            o.out = *out / dir;
            plans.emplace_back(o, build_settings(o));
            chosen.push_back(&e);
          }
        } catch (const std::exception& e) {
          std::cerr << "vantage experiments: " << e.what() << "\n";
          return exit_bad_input;
        }
        if (chosen.empty()) {
          std::cerr << "vantage experiments: no experiment for --world " << *only << "\n";
          return exit_bad_input;
        }
        std::vector<std::pair<const Experiment*, RunRecord>> runs;
        for (std::size_t i = 0; i < plans.size(); ++i) {
          const RunRecord run =
              in_arena(std::max(1, *threads), [&] { return run_simulated(plans[i].second, plans[i].first); });
          std::cout << chosen[i]->world << " " << chosen[i]->label << ": " << run.scans.size() << " scans, coverage "
                    << fixed(100.0 * run.coverage, 1) << " %, quality " << fixed(run.quality, 4) << ", distance "
                    << fixed(run.distance_m, 0) << " m, " << fixed(run.wall_s, 0) << " s" << std::endl;
          runs.emplace_back(chosen[i], run);
        }
        io::write_file_atomic(*out / "experiments.md", tables(runs, *seed));
        std::cout << "experiments: tables in " << (*out / "experiments.md").string() << "\n";
        return exit_ok;
      };
    }};

}  // namespace
}  // namespace vantage::cli
