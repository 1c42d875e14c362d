// 3DTK "uos" scans: `scanNNN.3d` (one `x y z` a line, cm, 3DTK axes, in
// acquisition order), `scanNNN.pose` (odometry prior) and `scanNNN.frames`
// (registration history, last line final), read into an organized Scan in our
// sensor frame (see uos_frame.hpp for the axis and unit conversion).
//
// The file order is profile after profile: the laser's 2D fan (cols beams,
// right to left at 0.5 deg) is stepped by the nodding/turning unit (rows
// steps). So point r*cols + c is beam c of profile r, as in PointBuffer.
// Missing and out-of-range returns are flagged, never removed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/scan.hpp"

namespace vantage::io {

// Any malformed or missing input; the message names the file and the line.
class UosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct UosOptions {
  std::uint32_t cols = 360;  // beams per profile (180 deg fan at 0.5 deg)
  std::uint32_t rows = 0;    // profiles; 0 = points / cols (must divide exactly)
  double beam_step_deg = 0.5;
  double first_beam_deg = -90.0;  // beam 0 looks right, the last one left
  // Returns closer than this are the robot's own body or mixed pixels.
  double min_range_m = 0.48;
  // Readings at or past this are the LMS "no echo" value (32.767 m).
  double max_range_m = 32.7;
  bool require_pose = true;  // a missing .pose is an error
};

// One line of a .frames file: a registration of the scan in the world.
struct UosFrame {
  Eigen::Isometry3d T_world_scan = Eigen::Isometry3d::Identity();  // our frames, metres
  int algorithm = 0;                                               // 3DTK's trailing flag (which algorithm produced it)
};

struct UosScan {
  // Points in the sensor frame; T_world_scan = final frame, else the prior.
  // Neither levels the scan: 3DTK's world frame is scan 0's sensor frame, and
  // nothing records the scanner's tilt on the base (3.9-4.9 deg on the 3DTK
  // scans) or an IMU's up. Analyse such a scan with the ground plane
  // estimated from it (AnalysisParams::estimate_ground_plane, on for
  // `vantage analyse --scan`).
  // scan.profile_step_rad is the angle between neighbouring profiles measured
  // on the data (median over the middle beams; 0 when fewer than two valid
  // neighbours), for the shape test alongside fan.beam_step_rad.
  Scan scan;
  Eigen::Isometry3d T_world_scan_prior = Eigen::Isometry3d::Identity();  // from .pose
  std::optional<Eigen::Isometry3d> T_world_scan_registered;              // last .frames line
  std::vector<UosFrame> frames;                                          // whole .frames history
};

// Reads `path` (the .3d file) and the .pose / .frames beside it.
UosScan read_uos_scan(const std::filesystem::path& path, const UosOptions& options = {});

// `dir`/scanNNN.3d for index NNN (three digits, as 3DTK names them).
std::filesystem::path uos_scan_path(const std::filesystem::path& dir, unsigned index);

// The parts on their own.
PointBuffer read_uos_points(const std::filesystem::path& path, const UosOptions& options = {});
// The same from text in memory; `name` stands for the file in messages.
PointBuffer parse_uos_points(std::string_view text, const std::string& name, const UosOptions& options = {});
// Poses and frames beyond the world extent (kernels/core/world_extent.hpp) are refused.
Eigen::Isometry3d read_uos_pose(const std::filesystem::path& path);
std::vector<UosFrame> read_uos_frames(const std::filesystem::path& path);
Eigen::Isometry3d parse_uos_pose(std::string_view text, const std::string& name);
std::vector<UosFrame> parse_uos_frames(std::string_view text, const std::string& name);

}  // namespace vantage::io
