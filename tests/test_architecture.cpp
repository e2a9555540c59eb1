// The one-way data flow of docs/architecture.md, checked on the sources: each
// folder includes only the project folders its row of the table allows, and
// each third-party library's headers appear only where the table puts them
// (Embree in visibility, OMPL in tours/planner.cpp, the MIP/SAT/LP libraries
// in solvers, ...). A solver that includes a mesh, visibility or Embree
// header fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace vp {
namespace {

namespace fs = std::filesystem;

// Project folders each stage may include (its own included), as in the
// "may depend on" column of docs/architecture.md.
const std::map<std::string, std::set<std::string>>& allowed_folders() {
  static const std::map<std::string, std::set<std::string>> table{
      {"core", {"core"}},
      {"mesh", {"core", "mesh"}},
      {"views", {"core", "mesh", "views"}},
      {"instance", {"core", "mesh", "views", "instance"}},
      {"solution", {"core", "instance", "solution"}},
      {"visibility", {"core", "mesh", "views", "instance", "visibility"}},
      {"solvers", {"core", "instance", "solution", "solvers"}},
      {"tours", {"core", "mesh", "instance", "solution", "visibility", "tours"}},
      {"report", {"core", "instance", "solution", "views", "visibility", "campaign", "report"}},
      {"campaign", {"core", "mesh", "views", "visibility", "instance", "solution", "solvers", "tours", "campaign"}},
      {"explore", {"core", "mesh", "instance", "solution", "solvers", "tours", "report", "explore"}},
  };
  return table;
}

// Third-party headers by the start of their include path, and the stages
// (or single files, folder/file.cpp) that may include them.
const std::vector<std::pair<std::string, std::set<std::string>>>& allowed_libraries() {
  static const std::vector<std::pair<std::string, std::set<std::string>>> table{
      {"embree", {"visibility"}},
      {"assimp/", {"mesh", "explore"}},
      {"ompl/", {"tours/planner.cpp"}},
      {"Cbc", {"solvers"}},
      {"Clp", {"solvers"}},
      {"Coin", {"solvers"}},
      {"Osi", {"solvers"}},
      {"Ip", {"solvers"}},
      {"cadical", {"solvers"}},
      {"cs.h", {"solvers"}},
      {"sqlite3", {"report/export.cpp"}},
      {"nlopt", {"explore"}},
      {"stb_", {"report/render.cpp", "report/annotate.cpp"}},
      {"CLI/", {"cli/main.cpp"}},
      {"tbb/", {"instance", "visibility", "solvers"}},
  };
  return table;
}

struct Include {
  std::string file;  // folder/name relative to src/ (solvers/... for solvers)
  int line;
  std::string target;
  bool quoted;
};

std::vector<Include> includes_of(const fs::path& dir, const std::string& prefix) {
  std::vector<Include> out;
  const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp")) continue;
    std::ifstream in(e.path());
    int n = 0;
    for (std::string line; std::getline(in, line);) {
      ++n;
      std::smatch m;
      if (std::regex_search(line, m, inc))
        out.push_back({prefix + fs::relative(e.path(), dir).generic_string(), n, m[2].str(), m[1].str() == "\""});
    }
  }
  return out;
}

// What breaks the table, one message an include.
std::vector<std::string> violations(const std::vector<Include>& includes) {
  std::vector<std::string> out;
  for (const Include& i : includes) {
    const std::string stage = i.file.substr(0, i.file.find('/'));
    if (stage == "cli") continue;  // the command: everything above
    const std::string at = i.file + ":" + std::to_string(i.line) + ": ";
    const auto row = allowed_folders().find(stage);
    if (row == allowed_folders().end()) {
      out.push_back(at + "folder " + stage + " is not in docs/architecture.md's table");
      continue;
    }
    if (i.quoted) {
      if (i.target.find('/') == std::string::npos) continue;  // a sibling header by its bare name
      const std::string folder = i.target.substr(0, i.target.find('/'));
      if (!row->second.count(folder)) out.push_back(at + stage + " includes " + i.target);
      continue;
    }
    for (const auto& [start, where] : allowed_libraries())
      if (i.target.rfind(start, 0) == 0 && !where.count(stage) && !where.count(i.file))
        out.push_back(at + "<" + i.target + "> outside the stages that may use it");
  }
  return out;
}

TEST(Architecture, IncludesFollowTheDependencyTable) {
  const fs::path root = VPBENCH_SOURCE_DIR;
  if (!fs::exists(root / "src") || !fs::exists(root / "solvers")) GTEST_SKIP() << "sources not at " << root;
  std::vector<Include> all = includes_of(root / "src", "");
  for (Include& i : includes_of(root / "solvers", "solvers/")) all.push_back(i);
  ASSERT_GT(all.size(), 500u);
  for (const std::string& v : violations(all)) ADD_FAILURE() << v;
}

// The check reports what it is meant to: a solver including a mesh or an
// Embree header, OMPL outside the planner; not Embree in visibility.
TEST(Architecture, TheCheckCatchesASolverIncludingAMeshOrEmbree) {
  const std::vector<Include> bad{{"solvers/greedy.cpp", 3, "mesh/mesh.hpp", true},
                                 {"solvers/rl/agents.cpp", 4, "visibility/ray_scene.hpp", true},
                                 {"solvers/greedy.cpp", 5, "embree3/rtcore.h", false},
                                 {"tours/tour.cpp", 6, "ompl/base/State.h", false},
                                 {"gui/x.cpp", 1, "core/io.hpp", true}};
  EXPECT_EQ(violations(bad).size(), bad.size());
  const std::vector<Include> good{{"visibility/ray_scene.cpp", 1, "embree3/rtcore.h", false},
                                  {"tours/planner.cpp", 2, "ompl/base/State.h", false},
                                  {"solvers/greedy.cpp", 3, "instance/instance.hpp", true},
                                  {"solvers/greedy.cpp", 4, "greedy.hpp", true}};
  EXPECT_TRUE(violations(good).empty());
}

// Names a source file keeps to itself: functions and constants at the top
// level of an anonymous namespace, and `static` ones at file scope (the
// project's layout: clang-format puts each definition's name on its first
// line, at column 0).
std::set<std::string> file_local_names(const fs::path& file) {
  static const std::regex function(R"(^(?:static\s+)?(?:inline\s+)?[A-Za-z_][\w:<>,\*& ]*?[\s\*&](\w+)\()");
  static const std::regex constant(R"(^(?:static\s+)?(?:constexpr|const)\s[^=(]*?(\w+)(?:\[\])?\s*(?:=|\{))");
  static const std::set<std::string> not_names{"TEST", "TEST_P", "INSTANTIATE_TEST_SUITE_P", "operator"};
  std::set<std::string> out;
  std::ifstream in(file);
  std::vector<bool> open;  // the namespaces open at this line, true for anonymous ones
  const std::regex opens(R"(^namespace(\s+[\w:]+)?\s*\{)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, opens)) open.push_back(!m[1].matched);
    if (line.rfind("}  // namespace", 0) == 0 && !open.empty()) open.pop_back();
    const bool anonymous = std::find(open.begin(), open.end(), true) != open.end();
    const bool is_static = line.rfind("static ", 0) == 0;
    if (!anonymous && !is_static) continue;
    if ((std::regex_search(line, m, function) || std::regex_search(line, m, constant)) && !not_names.count(m[1]))
      out.insert(m[1]);
  }
  return out;
}

// A unity build (CMakeLists.txt, VPBENCH_UNITY) compiles the files of a
// target as one: two file-local functions of one name would overload each
// other, and a call could silently take the other file's (a test's
// `run(inst, "greedy", {}, rcc)` once did, reading {} as an rcc of 0). So
// within each target's folders no file-local name appears in two files.
std::vector<std::string> names_shared_within_targets(const fs::path& root) {
  const std::vector<std::vector<std::string>> targets{
      {"src/core"},     {"src/mesh"},     {"src/views"}, {"src/visibility"},
      {"src/instance"}, {"src/solution"}, {"solvers"},   {"src/campaign", "src/report"},
      {"src/tours"},    {"src/explore"},  {"src/cli"},   {"tests"}};
  std::vector<std::string> out;
  for (const auto& folders : targets) {
    std::map<std::string, std::string> first_file;
    for (const std::string& folder : folders)
      for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
        if (!e.is_regular_file() || e.path().extension() != ".cpp") continue;
        const std::string file = fs::relative(e.path(), root).generic_string();
        for (const std::string& name : file_local_names(e.path())) {
          auto [it, fresh] = first_file.emplace(name, file);
          if (!fresh) out.push_back(name + " in " + it->second + " and " + file);
        }
      }
  }
  return out;
}

TEST(Architecture, FileLocalNamesAreUniqueWithinATarget) {
  const fs::path root = VPBENCH_SOURCE_DIR;
  if (!fs::exists(root / "src") || !fs::exists(root / "tests")) GTEST_SKIP() << "sources not at " << root;
  // The scan finds what it must: names of this very file.
  const std::set<std::string> own = file_local_names(root / "tests" / "test_architecture.cpp");
  EXPECT_TRUE(own.count("file_local_names") && own.count("allowed_folders"));
  for (const std::string& clash : names_shared_within_targets(root)) ADD_FAILURE() << clash;
}

}  // namespace
}  // namespace vp
