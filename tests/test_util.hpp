#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mesh/mesh.hpp"

namespace vp::test {

inline std::filesystem::path temp_dir_of(const ::testing::TestInfo& test) {
  std::string name = test.name();  // "Name/3" for a parameterised test: one folder, not two
  for (char& c : name)
    if (c == '/') c = '_';
  return std::filesystem::temp_directory_path() /
         ("vpbench-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" + name);
}

// The current test's scratch folder, created on first use.
inline std::filesystem::path temp_dir() {
  auto base = temp_dir_of(*::testing::UnitTest::GetInstance()->current_test_info());
  std::filesystem::create_directories(base);
  return base;
}

// A passed test's scratch folder is removed when it ends; a failed test's
// stays, for its files to be read.
class RemoveScratchOfPassedTests final : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& test) override {
    if (!test.result()->Passed()) return;
    std::error_code ec;
    std::filesystem::remove_all(temp_dir_of(test), ec);
  }
};
inline const bool kScratchCleanupRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new RemoveScratchOfPassedTests);
  return true;
}();

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Where two texts differ, in one line that fits a CI log's first lines:
// the first differing line's number and both lines (cut to 160 characters);
// empty when they are equal.
inline std::string first_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(ia, la)), gb = static_cast<bool>(std::getline(ib, lb));
    if (!ga) la = "<end>";
    if (!gb) lb = "<end>";
    if (la != lb || (!ga && !gb))
      return "line " + std::to_string(line) + ": " + la.substr(0, 160) + " | " + lb.substr(0, 160);
  }
}

// Sanitizer builds run several times slower: CI sets VPBENCH_TEST_TIME_SCALE
// for them, and wall-clock expectations are multiplied by it.
inline double time_scale() {
  const char* env = std::getenv("VPBENCH_TEST_TIME_SCALE");
  double s = env ? std::atof(env) : 1.0;
  return s >= 1.0 ? s : 1.0;
}

// The vpbench binary under test, and a shell command's exit status (its
// stderr appended to the test's stderr.log).
inline std::string vpbench() { return VPBENCH_BINARY; }
inline int run_cmd(const std::string& cmd) {
  int st = std::system((cmd + " 2>>" + (temp_dir() / "stderr.log").string()).c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

inline std::string shared_data() {
  if (const char* env = std::getenv("VPBENCH_SHARED_DATA")) return env;
  return VPBENCH_SHARED_DATA;
}

// Skips the test, saying why, when a file of ../shared/data is absent.
#define VP_REQUIRE_SHARED(path)                                                                           \
  do {                                                                                                    \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data absent: " << (path) << " (skipped)"; \
  } while (0)

// An axis-aligned square in the plane `axis` = offset, normal along +axis
// (or -axis with flip), as two triangles appended to `m`.
inline void add_square(TriMesh& m, int axis, double offset, double half, bool flip, const Vec3& centre = Vec3::Zero()) {
  int u = (axis + 1) % 3, v = (axis + 2) % 3;
  auto base = static_cast<std::int32_t>(m.vertices.size());
  for (int k = 0; k < 4; ++k) {
    Vec3 p = centre;
    p[axis] = offset;
    p[u] += (k == 1 || k == 2) ? half : -half;
    p[v] += (k >= 2) ? half : -half;
    m.vertices.push_back(p);
  }
  if (!flip) {
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  } else {
    m.triangles.push_back({base, base + 2, base + 1});
    m.triangles.push_back({base, base + 3, base + 2});
  }
}

}  // namespace vp::test
