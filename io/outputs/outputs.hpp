// The files of a run, written from what the engine exports: model.ply,
// navmap.pgm + navmap.yaml (ROS map_server), navmap.png and quality.png (with
// the driven paths and numbered scan positions), trajectory.csv, report.json
// and report.md. The program and an embedding controller write them alike.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/model/exports.hpp"
#include "engine/model/run_record.hpp"

namespace vantage::io {

// model.ply: the merged model with per-vertex normal, quality and scan id
// (binary little-endian), written atomically.
void write_model(const std::filesystem::path& path, const ModelMesh& model);

// navmap.pgm + navmap.yaml (occupancy 1 - C_nc, unknown cells unknown),
// navmap.png (C_nc) and quality.png (mean AP per cell, colder = better) in
// `dir`, with the paths the base was sent on and the scan positions of `run`.
void write_maps(const std::filesystem::path& dir, const GridMap& navigation, const GridMap& quality,
                const RunRecord& run);

// Everything above into `dir` (created if missing): the model when given,
// the maps, trajectory.csv, report.md and, last, report.json. Each file is
// written whole or not at all, so a folder with report.json holds the whole
// set of one run.
void write_outputs(const std::filesystem::path& dir, const RunRecord& run, const GridMap& navigation,
                   const GridMap& quality, const ModelMesh* model = nullptr);

// The names write_outputs writes, report.json first.
const std::vector<std::string>& output_files();
// Removes a previous run's outputs from `dir` (report.json first), so a new
// run never leaves its files beside another's; FileError when one cannot go.
void remove_outputs(const std::filesystem::path& dir);

}  // namespace vantage::io
