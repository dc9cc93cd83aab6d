// The architecture as a test: which component may include which (docs/architecture.md). The UAV
// side (msgs, control, perception, planning, mpc, stack) must see nothing of the truth side
// (world, sensors, the UGV's driver, the trial, campaigns), nor the YAML loader, nor the libraries
// that model the world; and no component includes one above it, so the layers cannot form a cycle.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

// What each component may include of conisim, itself included. Bottom up; a component may only
// name components listed before it, which is what makes the graph acyclic.
const std::vector<std::pair<std::string, std::set<std::string>>> kLayers = {
    {"core", {"core"}},
    {"math", {"core", "math"}},
    {"dynamics", {"core", "math", "dynamics"}},
    {"msgs", {"core", "math", "dynamics", "msgs"}},
    {"control", {"core", "math", "dynamics", "msgs", "control"}},
    {"perception", {"core", "math", "dynamics", "msgs", "perception"}},
    {"planning", {"core", "math", "dynamics", "msgs", "planning"}},
    {"mpc", {"core", "math", "dynamics", "msgs", "control", "mpc"}},
    {"stack", {"core", "math", "dynamics", "msgs", "control", "perception", "planning", "mpc", "stack"}},
    {"pybridge", {"core", "math", "dynamics", "msgs", "planning", "pybridge"}},
    {"io", {"core", "math", "io"}},
    {"export", {"core", "math", "io", "export"}},
    {"world", {"core", "math", "world"}},
    {"sensors", {"core", "math", "dynamics", "msgs", "io", "world", "sensors"}},
    {"ugv", {"core", "math", "dynamics", "control", "world", "ugv"}},
    {"config",
     {"core", "math", "dynamics", "msgs", "control", "perception", "planning", "mpc", "io", "world", "sensors", "ugv",
      "config"}},
    {"sim",
     {"core", "math", "dynamics", "msgs", "control", "perception", "planning", "mpc", "stack", "io", "world", "sensors",
      "ugv", "config", "sim"}},
    {"campaign",
     {"core", "math", "dynamics", "msgs", "control", "perception", "planning", "mpc", "stack", "io", "world", "sensors",
      "ugv", "config", "sim", "campaign"}},
};
const std::set<std::string> kUavSide = {"msgs", "control", "perception", "planning", "mpc", "stack"};
// Third-party headers of the truth side and of the loader: the UAV side never sees a map or YAML.
const std::vector<std::string> kTruthLibraries = {"yaml-cpp/", "fcl/", "octomap/", "H5Cpp", "hdf5"};
// Headers of a component above that a component may still use: none (the shared vocabulary,
// field visitors and error types, lives in core).
const std::set<std::string> kSharedVocabulary = {};

struct Violation {
  std::string file;
  int line;
  std::string what;
};

/// Every `#include` of `text` (the file `file` of component `component`) that breaks the layers.
std::vector<Violation> violations(const std::string& component, const std::string& file, const std::string& text) {
  std::vector<Violation> out;
  std::set<std::string> allowed;
  for (const auto& [name, deps] : kLayers)
    if (name == component) allowed = deps;
  const bool uav_side = kUavSide.count(component) > 0;
  static const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  static const std::regex conisim_re(R"(^conisim/([a-z_]+)/.+)");
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (!std::regex_search(line, m, include_re)) continue;
    const std::string header = m[1];
    std::smatch c;
    if (std::regex_match(header, c, conisim_re)) {
      const std::string dep = c[1];
      const bool vocabulary = kSharedVocabulary.count(header.substr(std::string("conisim/").size())) > 0;
      if (!allowed.count(dep) && !vocabulary)
        out.push_back({file, n, component + " includes " + header + " (component '" + dep + "' is not below it)"});
    } else if (uav_side) {
      for (const auto& lib : kTruthLibraries)
        if (header.rfind(lib, 0) == 0) out.push_back({file, n, "UAV-side " + component + " includes " + header});
    }
  }
  return out;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The violations in every header and source of every component in the tree.
std::vector<Violation> tree_violations(const std::set<std::string>& only = {}) {
  std::vector<Violation> out;
  const fs::path root(CONISIM_SOURCE_DIR);
  for (const auto& [component, deps] : kLayers) {
    if (!only.empty() && !only.count(component)) continue;
    for (const fs::path& dir : {root / "include" / "conisim" / component, root / "src" / component}) {
      if (!fs::is_directory(dir)) continue;
      for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        const std::string ext = e.path().extension().string();
        if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
        for (auto& v : violations(component, fs::relative(e.path(), root).string(), read(e.path()))) out.push_back(v);
      }
    }
  }
  return out;
}

std::string describe(const std::vector<Violation>& v) {
  std::string s;
  for (const auto& x : v) s += x.file + ":" + std::to_string(x.line) + ": " + x.what + "\n";
  return s;
}

TEST(Wall, UavSideIncludesNothingOfTheTruthSide) {
  const auto v = tree_violations(kUavSide);
  EXPECT_TRUE(v.empty()) << describe(v);
}

TEST(Wall, EveryComponentIncludesOnlyTheLayersBelowIt) {
  const auto v = tree_violations();
  EXPECT_TRUE(v.empty()) << describe(v);
}

TEST(Wall, EveryComponentDirectoryIsInTheLayerTable) {
  // A new component must take its place in the table, or the checks above would skip it.
  const fs::path root(CONISIM_SOURCE_DIR);
  std::set<std::string> known;
  for (const auto& [name, deps] : kLayers) known.insert(name);
  for (const char* exempt : {"cli", "deps", "python"})
    known.insert(exempt);  // the top: the program, its self-test, the Python module
  for (const fs::path& dir : {root / "include" / "conisim", root / "src"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory()) {
        EXPECT_TRUE(known.count(e.path().filename().string())) << e.path() << " is not in kLayers";
      }
}

TEST(Wall, TheCheckCatchesEachKindOfBreach) {
  // The checker itself, on text: it must be able to fail.
  EXPECT_EQ(violations("planning", "p.cpp", "#include \"conisim/world/world.hpp\"\n").size(), 1u);
  EXPECT_EQ(violations("stack", "s.cpp", "  #  include \"conisim/sim/plant.hpp\"\n").size(), 1u);
  EXPECT_EQ(violations("perception", "f.hpp", "#include \"conisim/sensors/lidar.hpp\"\n").size(), 1u);
  EXPECT_EQ(violations("mpc", "m.cpp", "#include \"conisim/config/loader.hpp\"\n").size(), 1u);
  EXPECT_EQ(violations("dynamics", "d.hpp", "#include \"conisim/config/scenario.hpp\"\n").size(), 1u);
  EXPECT_EQ(violations("control", "c.cpp", "#include <yaml-cpp/yaml.h>\n#include <octomap/OcTree.h>\n").size(), 2u);
  EXPECT_EQ(violations("world", "w.cpp", "#include \"conisim/sim/simulation.hpp\"\n").size(), 1u);  // upward
  const auto v = violations("planning", "p.cpp", "#include <vector>\n\n#include \"conisim/ugv/driver.hpp\"\n");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].line, 3);
  // What is allowed passes.
  EXPECT_TRUE(violations("planning", "p.cpp",
                         "#include <Eigen/Core>\n#include \"conisim/msgs/observation.hpp\"\n"
                         "#include \"conisim/core/fields.hpp\"\n// #include \"conisim/world/world.hpp\"\n")
                  .empty());
  EXPECT_TRUE(violations("sim", "s.cpp", "#include \"conisim/world/world.hpp\"\n#include <yaml-cpp/yaml.h>\n").empty());
}

}  // namespace
