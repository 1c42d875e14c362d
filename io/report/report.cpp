#include "io/report/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "io/core/files.hpp"

namespace vantage::io {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Roll, pitch, yaw (Z-Y-X, degrees) of a rotation.
std::array<double, 3> rpy_deg(const Eigen::Matrix3d& R) {
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {roll * kDeg, pitch * kDeg, yaw * kDeg};
}

nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  const auto rpy = rpy_deg(T.rotation());
  const Eigen::Vector3d t = T.translation();
  return {{"x", t.x()}, {"y", t.y()}, {"z", t.z()}, {"roll_deg", rpy[0]}, {"pitch_deg", rpy[1]}, {"yaw_deg", rpy[2]}};
}

nlohmann::json times_json(const StageTimes& s) {
  return {{"scan_s", s.scan_s},       {"mesh_s", s.mesh_s},       {"register_s", s.register_s},
          {"analyse_s", s.analyse_s}, {"project_s", s.project_s}, {"navmap_s", s.navmap_s},
          {"plan_s", s.plan_s},       {"drive_s", s.drive_s},     {"total_s", s.total()}};
}

StageTimes max_times(const RunRecord& run) {
  StageTimes m;
  for (const auto& s : run.scans) {
    const StageTimes& t = s.time;
    m.scan_s = std::max(m.scan_s, t.scan_s);
    m.mesh_s = std::max(m.mesh_s, t.mesh_s);
    m.register_s = std::max(m.register_s, t.register_s);
    m.analyse_s = std::max(m.analyse_s, t.analyse_s);
    m.project_s = std::max(m.project_s, t.project_s);
    m.navmap_s = std::max(m.navmap_s, t.navmap_s);
    m.plan_s = std::max(m.plan_s, t.plan_s);
    m.drive_s = std::max(m.drive_s, t.drive_s);
  }
  return m;
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// Shortest text that reads back to the same double.
std::string exact(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

}  // namespace

nlohmann::json report_json(const RunRecord& run) {
  nlohmann::json j;
  j["format"] = "vantage-report-1";
  j["world"] = run.world;
  j["planner"] = run.planner;
  j["seed"] = run.seed;
  j["weights"] = {{"w_A", run.weights[0]}, {"w_Q", run.weights[1]}, {"w_O", run.weights[2]}, {"w_C", run.weights[3]}};
  j["summary"] = {{"scans", run.scans.size()},
                  {"distance_m", run.distance_m},
                  {"coverage", run.coverage},
                  {"quality_score", run.quality},
                  {"stop_reason", to_string(run.stop_reason)}};
  nlohmann::json scans = nlohmann::json::array();
  nlohmann::json per_scan = nlohmann::json::array();
  for (const auto& s : run.scans) {
    nlohmann::json plan = {
        {"found", s.plan.found},
        {"candidates", s.plan.candidates},
        {"target", {{"x", s.plan.target_x}, {"y", s.plan.target_y}, {"yaw_deg", s.plan.target_yaw * kDeg}}},
        {"utility", s.plan.utility},
        {"A", s.plan.gain_A},
        {"Q", s.plan.quality_Q},
        {"O", s.plan.interest_O},
        {"C", s.plan.cost_C},
        {"path_length_m", s.plan.path_length_m},
        {"path", s.plan.path}};
    scans.push_back({{"index", s.index},
                     {"valid_points", s.valid_points},
                     {"pose", pose_json(s.T_world_scan)},
                     {"prior", pose_json(s.T_world_prior)},
                     {"distance_m", s.distance_m},
                     {"coverage", s.coverage},
                     {"quality_score", s.quality},
                     {"registration",
                      {{"attempted", s.registration.attempted},
                       {"converged", s.registration.converged},
                       {"fitness", s.registration.fitness},
                       {"inlier_ratio", s.registration.inlier_ratio},
                       {"loop_closures", s.registration.loop_closures},
                       {"correction_m", s.registration.correction_m}}},
                     {"plan", plan},
                     {"drive",
                      {{"attempted", s.driven},
                       {"reached", s.drive.reached},
                       {"distance_m", s.drive.distance_m},
                       {"stop_reason", s.drive.why_stopped}}}});
    nlohmann::json t = times_json(s.time);
    t["scan"] = s.index;
    per_scan.push_back(t);
  }
  j["scans"] = scans;
  j["config"] = run.config_toml;
  j["timing"] = {{"wall_s", run.wall_s}, {"max", times_json(max_times(run))}, {"per_scan", per_scan}};
  return j;
}

std::string report_markdown(const RunRecord& run) {
  std::ostringstream md;
  md << "# vantage exploration report\n\n";
  md << "World `" << run.world << "`, planner `" << run.planner << "`, seed " << run.seed << ", weights w_A "
     << exact(run.weights[0]) << ", w_Q " << exact(run.weights[1]) << ", w_O " << exact(run.weights[2]) << ", w_C "
     << exact(run.weights[3]) << ".\n\n";
  md << "Stopped by: " << to_string(run.stop_reason) << ".\n\n";
  md << "## Result (layout of the paper's Table III)\n\n";
  md << "| | Travel Distance | Quality Score | Coverage | Scans |\n|---|---|---|---|---|\n";
  md << "| " << run.planner << " | " << fixed(run.distance_m, 1) << " m | " << fixed(run.quality, 4) << " | "
     << fixed(100.0 * run.coverage, 1) << " % | " << run.scans.size() << " |\n\n";
  md << "## Scans\n\n";
  md << "| scan | x m | y m | yaw deg | distance m | coverage % | quality | ICP fitness | loops | next u |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : run.scans) {
    const Eigen::Vector3d t = s.T_world_scan.translation();
    md << "| " << s.index << " | " << fixed(t.x(), 2) << " | " << fixed(t.y(), 2) << " | "
       << fixed(rpy_deg(s.T_world_scan.rotation())[2], 1) << " | " << fixed(s.distance_m, 1) << " | "
       << fixed(100.0 * s.coverage, 1) << " | " << fixed(s.quality, 4) << " | "
       << (s.registration.attempted ? fixed(s.registration.fitness, 3) : std::string("-")) << " | "
       << s.registration.loop_closures << " | " << (s.plan.found ? fixed(s.plan.utility, 4) : std::string("-"))
       << " |\n";
  }
  const StageTimes m = max_times(run);
  md << "\n## Maximum time per stage (layout of the paper's Table X)\n\n";
  md << "| Process | Maximum Processing Time |\n|---|---|\n";
  md << "| Model Triangulation | " << fixed(1e3 * m.mesh_s, 1) << " ms |\n";
  md << "| 6D SLAM | " << fixed(1e3 * m.register_s, 1) << " ms |\n";
  md << "| 3D Analysis | " << fixed(1e3 * (m.analyse_s + m.project_s + m.navmap_s), 1) << " ms |\n";
  md << "| Target Evaluation | " << fixed(1e3 * m.plan_s, 1) << " ms |\n";
  md << "| Maximum Total Time | "
     << fixed(1e3 * (m.mesh_s + m.register_s + m.analyse_s + m.project_s + m.navmap_s + m.plan_s), 1) << " ms |\n\n";
  md << "Simulated scanning took at most " << fixed(1e3 * m.scan_s, 1) << " ms per scan; the whole run "
     << fixed(run.wall_s, 1) << " s wall clock.\n";
  return md.str();
}

std::string trajectory_csv(const RunRecord& run) {
  std::ostringstream csv;
  csv << "kind,scan,x,y,z,yaw_deg,distance_m\n";
  double travelled = 0.0;
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    const ScanRecord& s = run.scans[k];
    const Eigen::Vector3d t = s.T_world_scan.translation();
    travelled = s.distance_m;
    csv << "scan," << s.index << "," << exact(t.x()) << "," << exact(t.y()) << "," << exact(t.z()) << ","
        << exact(rpy_deg(s.T_world_scan.rotation())[2]) << "," << exact(travelled) << "\n";
    if (k + 1 == run.scans.size() || !s.plan.found) continue;
    // Path rows: metres along the planned path from its first point. The base
    // rounds corners (pure pursuit), so the next scan row's driven total is
    // not this path's end added to the last one.
    const auto& path = s.plan.path;
    double along = 0.0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (i > 0) along += std::hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
      double heading = 0.0;
      if (i + 1 < path.size())
        heading = std::atan2(path[i + 1][1] - path[i][1], path[i + 1][0] - path[i][0]);
      else if (i > 0)
        heading = std::atan2(path[i][1] - path[i - 1][1], path[i][0] - path[i - 1][0]);
      csv << "path," << run.scans[k + 1].index << "," << exact(path[i][0]) << "," << exact(path[i][1]) << ",,"
          << exact(heading * kDeg) << "," << exact(along) << "\n";
    }
  }
  return csv.str();
}

void write_reports(const std::filesystem::path& dir, const RunRecord& run) {
  write_file_atomic(dir / "trajectory.csv", trajectory_csv(run));
  write_file_atomic(dir / "report.md", report_markdown(run));
  write_file_atomic(dir / "report.json", report_json(run).dump(2) + "\n");  // last: the set is complete
}

}  // namespace vantage::io
