// Every fuzz target over its corpus (tests/fuzz/corpus/<target>/): the seeds
// and every input a fuzzer once found a failure with. A target lets through
// only its reader's own error, so a test fails on any other exception (and,
// in a sanitized build, on any memory or undefined-behaviour report).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.hpp"

namespace vantage::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(VANTAGE_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzCorpus : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzCorpus, EveryInputIsReadOrRefusedWithTheReadersError) {
  const Target& t = GetParam();
  const std::vector<fs::path> files = corpus(t.name);
  ASSERT_GE(files.size(), 3u) << "tests/fuzz/corpus/" << t.name << " needs seeds";
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    EXPECT_NO_THROW(t.run(bytes.str()));
  }
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzCorpus, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<Target>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace vantage::fuzz
