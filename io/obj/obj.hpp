// Wavefront OBJ meshes as a world: vertices `v x y z`, faces `f a b c ...`
// (polygons are fanned into triangles; `a/t/n` forms and negative, relative
// indices accepted), and groups `g NAME` (or objects `o NAME`), which become
// surface labels. Texture, normal, material and smoothing lines are skipped.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace vantage::io {

struct ObjMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;  // 0-based vertex indices
  std::vector<std::uint32_t> face_group;            // index into groups, per face
  std::vector<std::string> groups;                  // in order of first use; "default" before any g
};

// Malformed input; the message reads "FILE:LINE: what (field 'value')".
class ObjError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

ObjMesh read_obj(const std::filesystem::path& path);
// Same, from text already in memory; `name` stands for the file in messages.
ObjMesh parse_obj(const std::string& text, const std::string& name);

}  // namespace vantage::io
