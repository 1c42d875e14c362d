// The files of a run, written from what the engine exports: model.ply,
// navmap.pgm + navmap.yaml (ROS map_server), navmap.png and quality.png (with
// the driven paths and numbered scan positions), trajectory.csv, report.json
// and report.md. The program and an embedding controller write them alike.
#pragma once

#include <filesystem>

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
// the maps, trajectory.csv, report.json and report.md. Each file is written
// whole or not at all.
void write_outputs(const std::filesystem::path& dir, const RunRecord& run, const GridMap& navigation,
                   const GridMap& quality, const ModelMesh* model = nullptr);

}  // namespace vantage::io
