// OBJ reader: vertices, fanned polygons, index forms, groups; every malformed
// line gives an error naming the file and the line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/obj/obj.hpp"

namespace vantage::io {
namespace {

std::string error_of(const std::string& text, const std::string& name = "bad.obj") {
  try {
    parse_obj(text, name);
  } catch (const ObjError& e) {
    return e.what();
  }
  return "";
}

TEST(Obj, ReadsVerticesFacesAndGroups) {
  const std::string text =
      "# a ground quad and a triangle roof\r\n"
      "mtllib scene.mtl\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0  # trailing comment\n"
      "vt 0 0\nvn 0 0 1\n"
      "f 1 2 3 4\n"  // before any g: group "default", fanned
      "g roof top\n"
      "v 0.5 0.5 2.5 1.0\n"  // optional w
      "usemtl red\ns off\n"
      "f 1/1/1 2//1 -1\n"  // v/t/n, v//n and relative forms
      "g ground\n"
      "f 3 4 5\n";
  const ObjMesh m = parse_obj(text, "scene.obj");
  ASSERT_EQ(m.vertices.size(), 5u);
  EXPECT_FLOAT_EQ(m.vertices[4][2], 2.5f);
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.faces[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(m.faces[2], (std::array<std::uint32_t, 3>{0, 1, 4}));
  ASSERT_EQ(m.groups.size(), 3u);
  EXPECT_EQ(m.groups[0], "default");
  EXPECT_EQ(m.groups[1], "roof top");
  EXPECT_EQ(m.groups[2], "ground");
  EXPECT_EQ(m.face_group, (std::vector<std::uint32_t>{0, 0, 1, 2}));
}

TEST(Obj, MalformedLinesNameFileLineAndValue) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  struct Case {
    std::string text, line, words;
  } cases[] = {
      {head + "v 1 2 x\n", "bad.obj:4:", "vertex z is not a number ('x')"},
      {head + "v 1 2\n", "bad.obj:4:", "vertex needs x y z"},
      {head + "v nan 0 0\n", "bad.obj:4:", "vertex x is not finite ('nan')"},
      {head + "f 1 2\n", "bad.obj:4:", "face needs at least 3 vertices"},
      {head + "f 1 2 4\n", "bad.obj:4:", "out of range (3 vertices so far) ('4')"},
      {head + "f 1 2 0\n", "bad.obj:4:", "out of range"},
      {head + "f 1 2 -4\n", "bad.obj:4:", "('-4')"},
      {head + "f 1 2 a/1\n", "bad.obj:4:", "not an integer ('a/1')"},
      {head + "\n\nfoo 1 2\n", "bad.obj:6:", "unknown keyword ('foo')"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find(c.line), std::string::npos) << "got: " << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << "got: " << e;
  }
  EXPECT_NO_THROW(parse_obj(head + "f 1 2 3\n", "good.obj"));
}

TEST(Obj, FileErrorsNameTheFile) {
  const auto dir = std::filesystem::path(testing::TempDir()) / ("vantage_obj_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "broken.obj";
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n";
  }
  try {
    read_obj(path);
    FAIL() << "expected an ObjError";
  } catch (const ObjError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":5:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_obj(dir / "missing.obj"), ObjError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage::io

namespace vantage::io {
namespace {

// Property: whatever the bytes, the reader returns a mesh whose indices are in
// range, or throws ObjError; it never crashes or throws anything else.
TEST(Obj, MutatedFilesEitherParseConsistentlyOrThrowObjError) {
  const std::string base =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\ng a\nf 1 2 3 4\nvn 0 0 1\ng b\nf -1 -2 -3\nf 1/1/1 2/2/2 3/3/3\n";
  const char alphabet[] = "0123456789 -+./\n#vfgoe\t\rnaixX";
  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::size_t>(state >> 33);
  };
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = next() % (text.size() + 1);
      switch (next() % 3) {
        case 0: text.insert(at, 1, alphabet[next() % (sizeof(alphabet) - 1)]); break;
        case 1:
          if (at < text.size()) text.erase(at, 1);
          break;
        default:
          if (at < text.size()) text[at] = alphabet[next() % (sizeof(alphabet) - 1)];
          break;
      }
    }
    try {
      const ObjMesh m = parse_obj(text, "fuzz.obj");
      ++parsed;
      ASSERT_EQ(m.faces.size(), m.face_group.size());
      for (const auto& f : m.faces)
        for (auto i : f) ASSERT_LT(i, m.vertices.size()) << text;
      for (auto g : m.face_group) ASSERT_LT(g, m.groups.size());
    } catch (const ObjError& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("fuzz.obj:", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(parsed, 100);
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace vantage::io
