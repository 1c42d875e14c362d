// The files of an exploration, written from an Engine's exports: model.ply,
// navmap.pgm/.yaml/.png, quality.png, trajectory.csv, report.json, report.md.
#pragma once

#include <filesystem>
#include <string>

#include "engine/api/vantage.hpp"

namespace vantage {

struct OutputOptions {
  std::string world;  // names the site in the reports
  bool model = true;  // write model.ply (the largest file)
};

// Into `dir` (created if missing), each file whole or not at all, report.json
// last: a folder holding report.json holds a whole set. Throws io::FileError
// (std::runtime_error) naming the file when one cannot be written.
void write_outputs(const std::filesystem::path& dir, const Engine& engine, const OutputOptions& options = {});

// Removes those files of an earlier run from `dir` (report.json first), so a
// new run's outputs never stand beside another's.
void remove_outputs(const std::filesystem::path& dir);

}  // namespace vantage
