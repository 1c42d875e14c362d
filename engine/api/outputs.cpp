#include "engine/api/outputs.hpp"

#include "io/outputs/outputs.hpp"

namespace vantage {

void write_outputs(const std::filesystem::path& dir, const Engine& engine, const OutputOptions& options) {
  const RunRecord run = engine.record(options.world);
  if (options.model) {
    const ModelMesh model = engine.model();
    io::write_outputs(dir, run, engine.navigation_map(), engine.quality_map(), &model);
  } else {
    io::write_outputs(dir, run, engine.navigation_map(), engine.quality_map());
  }
}

void remove_outputs(const std::filesystem::path& dir) { io::remove_outputs(dir); }

}  // namespace vantage
