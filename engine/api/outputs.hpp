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

// Into `dir` (created if missing), each file whole or not at all. Throws
// io::FileError (std::runtime_error) naming the file when one cannot be written.
void write_outputs(const std::filesystem::path& dir, const Engine& engine, const OutputOptions& options = {});

}  // namespace vantage
