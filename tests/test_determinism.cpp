// Determinism through the real binary: the same seed gives byte-identical
// solution files for every registered solver (with --reproducible, which
// writes the wall-clock fields as 0), CBC with 1 and with 2 threads, and a
// campaign gives byte-identical records and solutions with -j 1 and -j 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "campaign/records.hpp"
#include "solution/solution.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::temp_dir;
using test::write_text;

using test::run_cmd;
using test::vpbench;
std::string shipped(const char* name) { return std::string(VPBENCH_SOURCE_DIR) + "/instances/" + name; }

std::vector<std::string> solver_names() {
  auto d = temp_dir();
  EXPECT_EQ(run_cmd(vpbench() + " solvers --json > " + (d / "solvers.json").string()), 0);
  std::vector<std::string> names;
  for (const auto& e : nlohmann::json::parse(read_text(d / "solvers.json"))) names.push_back(e["name"]);
  return names;
}

TEST(Determinism, EverySolverWritesByteIdenticalFilesForTheSameSeed) {
  auto d = temp_dir();
  const auto names = solver_names();
  ASSERT_GE(names.size(), 11u);
  for (const auto& s : names) {
    // CBC gets an instance it proves at once (its answer under a time limit
    // depends on where the clock stops it; exact's proof at rcc 0.99 is
    // CBC's too, which on the 40-view knot took 30 s and more on a loaded
    // machine); every other solver an iteration limit.
    const bool cbc = s == "ilp-cbc" || s == "exact";
    const std::string inst = cbc ? shipped("cube-sphere12.vpi") : shipped("knot-small-sphere40.vpi");
    std::vector<std::string> params{""};
    if (s == "ilp-cbc") params = {" --param threads=1", " --param threads=2"};
    for (const auto& p : params) {
      std::string base = vpbench() + " solve " + inst + " --solver " + s + p +
                         " --rcc 0.99 --seed 7 --iteration-limit 300 --time-limit 60 -q";
      for (const char* k : {"a", "b"})
        ASSERT_EQ(run_cmd(base + " --reproducible -o " + (d / (s + k + ".json")).string()), 0) << s << p;
      EXPECT_EQ(test::first_difference(read_text(d / (s + "a.json")), read_text(d / (s + "b.json"))), "") << s << p;
      // Without --reproducible only the measured fields differ.
      ASSERT_EQ(run_cmd(base + " -o " + (d / (s + "t.json")).string()), 0) << s << p;
      Solution timed = read_solution((d / (s + "t.json")).string());
      drop_measurements(timed);
      EXPECT_EQ(
          test::first_difference(to_json(timed).dump(1), to_json(read_solution((d / (s + "a.json")).string())).dump(1)),
          "")
          << s << p << " (timed run)";
    }
  }
}

TEST(Determinism, CampaignRecordsAreByteIdenticalForOneAndTwoJobs) {
  auto d = temp_dir();
  write_text(d / "c.json", std::string(R"({"format": "vpbench-campaign/1", "name": "repro",
    "instances": [{"scene": "cube", "views": "sphere:40"},
                  {"file": ")") +
                               shipped("knot-small-sphere40.vpi") + R"(", "name": "knot40"}],
    "solvers": [{"solver": "greedy"}, {"solver": "annealing"}, {"solver": "local-search"},
                {"solver": "rl-sarsa", "params": {"episodes": 200}}],
    "rcc": [0.99, 1.0], "seeds": [1, 2], "iteration_limit": 300, "time_limit": 60})");
  // Both runs write into the same folder (solution files name the instance's
  // path there); each run's files are read before the next one starts.
  std::vector<std::map<std::string, std::string>> files;
  std::vector<nlohmann::json> recs;
  for (const char* j : {"1", "2"}) {
    fs::remove_all(d / "out");
    ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "out").string() + " -j " + j +
                      " --reproducible -q"),
              0);
    recs = read_records((d / "out" / "results.jsonl").string(), false).records;
    ASSERT_EQ(recs.size(), 2u * 2u * (1u + 2u + 2u + 2u));  // instances x rcc x (greedy once, 3 stochastic x 2 seeds)
    auto& f = files.emplace_back();
    f["results.jsonl"] = read_text(d / "out" / "results.jsonl");
    for (const auto& r : recs) {
      EXPECT_TRUE(r["status"] == "FEASIBLE" || r["status"] == "OPTIMAL" || r["status"] == "TIME_LIMIT") << r.dump();
      EXPECT_EQ(r["wall_s"], 0);
      EXPECT_EQ(r["host"], "");
      f[r["solution"]] = read_text(d / "out" / r["solution"].get<std::string>());
    }
  }
  ASSERT_EQ(files[0].size(), files[1].size());
  for (const auto& [name, text] : files[0]) EXPECT_EQ(test::first_difference(text, files[1].at(name)), "") << name;
  // The canonical order: instance, label, rcc, seed.
  auto sorted = recs;
  sort_records(sorted);
  EXPECT_EQ(sorted, recs);
}

}  // namespace
}  // namespace vp
