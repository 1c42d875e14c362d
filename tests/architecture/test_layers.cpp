// The layers of the house, checked on the source: every #include "..." of
// kernels/, engine/, io/ and drivers/ against the folder's allow-list (the
// layout table of the README and docs/architecture.md), and against the
// CMake dependencies of the component it sits in (the manifest CMake writes),
// so a header reached without its library linked is caught too.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = VANTAGE_SOURCE_DIR;

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// What each folder may include, the longest matching prefix deciding.
// Everything of `tests/`, `bench/` and the program (engine/cli) is free.
struct Rule {
  std::string folder;
  std::vector<std::string> may_include;
};

const std::vector<Rule>& rules() {
  static const std::vector<Rule> r = {
      {"kernels/core/", {"kernels/core/"}},
      {"kernels/analysis/", {"kernels/core/", "kernels/analysis/"}},
      {"kernels/planning/", {"kernels/core/", "kernels/planning/"}},
      {"kernels/slam/", {"kernels/core/", "kernels/slam/"}},
      {"engine/model/", {"kernels/core/", "engine/model/"}},
      {"io/", {"kernels/core/", "engine/model/", "io/"}},
      {"drivers/", {"kernels/core/", "engine/model/", "drivers/"}},
      {"drivers/sim/", {"kernels/core/", "engine/model/", "drivers/", "io/"}},
      {"engine/analysis/", {"kernels/core/", "kernels/analysis/", "engine/model/", "engine/analysis/"}},
      {"engine/grid/", {"kernels/core/", "kernels/planning/", "engine/model/", "engine/grid/"}},
      {"engine/registration/", {"kernels/core/", "kernels/slam/", "engine/model/", "engine/registration/"}},
      {"engine/config/",
       {"kernels/", "engine/model/", "engine/analysis/", "engine/grid/", "engine/registration/", "engine/config/"}},
      {"engine/session/",
       {"kernels/", "engine/model/", "engine/analysis/", "engine/grid/", "engine/registration/", "engine/config/",
        "engine/session/"}},
      // The loop over the driver interfaces: drivers/*.hpp, not a backend.
      {"engine/simulation/", {"kernels/core/", "engine/model/", "engine/config/", "engine/simulation/", "drivers/"}},
      // The public interface and what it is built on; the outputs library.
      {"engine/api/", {"kernels/", "engine/", "io/", "drivers/"}},
      // The loop over the driver interfaces (drivers/*.hpp, not a backend) and the public Engine.
      {"engine/explore/",
       {"engine/model/", "engine/api/vantage.hpp", "engine/explore/", "drivers/base.hpp", "drivers/laser.hpp",
        "drivers/turret.hpp"}},
  };
  return r;
}

const Rule* rule_for(const std::string& file) {
  const Rule* best = nullptr;
  for (const Rule& r : rules())
    if (starts_with(file, r.folder) && (best == nullptr || r.folder.size() > best->folder.size())) best = &r;
  return best;
}

struct Include {
  std::string file;  // relative to the source root
  int line;
  std::string target;
};

std::vector<Include> project_includes() {
  std::vector<Include> out;
  for (const char* top : {"kernels", "engine", "io", "drivers"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kSource / top)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
      const std::string file = fs::relative(entry.path(), kSource).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      int n = 0;
      while (std::getline(in, text)) {
        ++n;
        const std::string tag = "#include \"";
        if (!starts_with(text, tag)) continue;
        const std::size_t end = text.find('"', tag.size());
        if (end != std::string::npos) out.push_back({file, n, text.substr(tag.size(), end - tag.size())});
      }
    }
  }
  return out;
}

// Component name -> folder and direct dependencies, from CMake's manifest.
struct Component {
  std::string folder;
  std::vector<std::string> deps;
};

std::map<std::string, Component> manifest() {
  std::map<std::string, Component> out;
  std::ifstream in(fs::path(VANTAGE_BINARY_DIR) / "vantage_components.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string name, folder, dep;
    if (!(words >> name >> folder)) continue;
    Component& c = out[name];
    c.folder = folder + "/";
    while (words >> dep) c.deps.push_back(dep);
  }
  return out;
}

// The component owning a file: the one whose folder is its longest prefix.
std::string owner(const std::map<std::string, Component>& components, const std::string& file) {
  std::string best, best_folder;
  for (const auto& [name, c] : components)
    if (starts_with(file, c.folder) && c.folder.size() > best_folder.size()) best = name, best_folder = c.folder;
  return best;
}

std::set<std::string> reachable(const std::map<std::string, Component>& components, const std::string& from) {
  std::set<std::string> seen{from};
  std::vector<std::string> todo{from};
  while (!todo.empty()) {
    const std::string name = todo.back();
    todo.pop_back();
    const auto it = components.find(name);
    if (it == components.end()) continue;
    for (const std::string& d : it->second.deps)
      if (seen.insert(d).second) todo.push_back(d);
  }
  return seen;
}

TEST(Layers, EveryIncludeIsAllowedForItsFolder) {
  const std::vector<Include> includes = project_includes();
  std::ostringstream bad;
  std::map<std::string, std::size_t> checked;  // per top folder: the walk found its sources
  for (const Include& inc : includes) {
    const Rule* rule = rule_for(inc.file);
    if (rule == nullptr) continue;  // engine/cli: the program may use everything
    if (!fs::exists(kSource / inc.target)) {
      bad << inc.file << ":" << inc.line << ": includes " << inc.target << ", which is no file of the project\n";
      continue;
    }
    ++checked[inc.file.substr(0, inc.file.find('/'))];
    const bool ok = std::any_of(rule->may_include.begin(), rule->may_include.end(),
                                [&](const std::string& p) { return starts_with(inc.target, p); });
    if (!ok)
      bad << inc.file << ":" << inc.line << ": includes " << inc.target << " (" << rule->folder
          << " may include only its own folder and the layers below it)\n";
  }
  for (const char* top : {"kernels", "engine", "io", "drivers"}) EXPECT_GT(checked[top], 0u) << top;
  EXPECT_EQ(bad.str(), "") << bad.str();
}

TEST(Layers, EveryIncludedComponentIsLinked) {
  const std::map<std::string, Component> components = manifest();
  ASSERT_GT(components.size(), 20u) << "no component manifest in the build tree";
  std::ostringstream bad;
  for (const Include& inc : project_includes()) {
    const std::string from = owner(components, inc.file), to = owner(components, inc.target);
    if (from.empty() || to.empty() || from == to) continue;
    if (!reachable(components, from).count(to))
      bad << inc.file << ":" << inc.line << ": includes " << inc.target << " of vantage::" << to
          << ", but vantage::" << from << " does not depend on it (its CMakeLists.txt)\n";
  }
  EXPECT_EQ(bad.str(), "") << bad.str();
}

// The model is the bottom of the engine: it depends on kernels/core alone.
TEST(Layers, TheModelLinksOnlyTheCoreKernels) {
  const std::map<std::string, Component> components = manifest();
  ASSERT_TRUE(components.count("model"));
  const std::set<std::string> deps = reachable(components, "model");
  EXPECT_EQ(deps, (std::set<std::string>{"model", "kernels_core"}));
  ASSERT_TRUE(components.count("drivers_core"));
  EXPECT_EQ(reachable(components, "drivers_core"), (std::set<std::string>{"drivers_core", "model", "kernels_core"}));
}

}  // namespace
