// Campaigns end to end through the real vpbench binary: parsing and bad files,
// isolated runs (crash, hang, memory), durable records under SIGKILL, emitted
// jobs through GNU parallel + merge, and reports.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "campaign/campaign.hpp"
#include "campaign/records.hpp"
#include "campaign/runner.hpp"
#include "core/error.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::read_text;
using test::temp_dir;
using test::write_text;

using test::run_cmd;
using test::vpbench;

// Two instances (an extracted scene and a shipped file) x three solvers x two seeds.
std::string tiny_campaign(const std::string& extra = "") {
  return std::string(R"({"format": "vpbench-campaign/1", "name": "tiny",
    "instances": [{"scene": "cube", "views": "sphere:40"},
                  {"file": ")") +
         VPBENCH_SOURCE_DIR + R"(/instances/cube-sphere12.vpi", "name": "cube12"}],
    "solvers": [{"solver": "greedy"}, {"solver": "lambda-greedy", "params": {"lambda": 1}}, {"solver": "annealing"}],
    "rcc": 1.0, "seeds": [1, 2], "time_limit": 0.3)" +
         extra + "}";
}

// The deterministic campaign of the kill/resume and emit/merge tests.
// Deterministic solvers only, and a time limit far above any run's time:
// CBC's proofs on sphere:30 at partial cover are the slowest runs, and they
// slow down several times on a loaded CI machine, where a limit they reach
// would make the outcome depend on the machine's speed.
std::string det_campaign() {
  return std::string(R"({"format": "vpbench-campaign/1", "name": "det",
    "instances": [{"scene": "cube", "views": "sphere:40"}, {"scene": "sphere", "views": "sphere:30"},
                  {"file": ")") +
         VPBENCH_SOURCE_DIR + R"(/instances/cube-sphere12.vpi", "name": "cube12"}],
    "solvers": [{"solver": "greedy"}, {"solver": "lambda-greedy", "params": {"lambda": [0, 1, 2]}},
                {"solver": "ilp-cbc"}],
    "rcc": {"from": 0.96, "to": 1.0, "step": 0.02}, "seeds": 1, "time_limit": 600})";
}

std::map<std::string, json> by_run(const std::vector<json>& recs) {
  std::map<std::string, json> m;
  for (const auto& r : recs) {
    EXPECT_FALSE(m.count(r["run_id"])) << "duplicated run " << r["run_id"];
    m[r["run_id"]] = outcome_fields(r);
  }
  return m;
}

// det_campaign() written to d/c.json and run directly into d/ref: its
// records by run id, the reference the other ways of running it must equal.
std::map<std::string, json> reference_run(const fs::path& d) {
  fs::remove_all(d / "ref");
  write_text(d / "c.json", det_campaign());
  EXPECT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "ref").string() + " -q"), 0);
  return by_run(read_records((d / "ref" / "results.jsonl").string(), false).records);
}

// The first few differences between two by_run maps, one line each: the run
// missing on one side, or the fields whose values differ; then the logs of
// the differing runs in `folders` (campaign output folders), which say how
// each run went.
std::string record_differences(const std::map<std::string, json>& got, const std::map<std::string, json>& want,
                               const std::vector<fs::path>& folders = {}) {
  std::string out;
  std::set<std::string> differing;
  int shown = 0;
  auto add = [&](const std::string& id, const std::string& line) {
    differing.insert(id);
    if (shown++ < 4) out += line + "\n";
  };
  for (const auto& [id, w] : want) {
    const auto g = got.find(id);
    if (g == got.end()) {
      add(id, "run " + id + " (" + w.value("label", "") + ") missing");
      continue;
    }
    for (const auto& [k, v] : w.items())
      if (!g->second.contains(k) || g->second[k] != v)
        add(id, "run " + id + " (" + w.value("label", "") + ", " + w.value("instance", "") + ") " + k + ": " +
                    (g->second.contains(k) ? g->second[k].dump() : "absent") + " instead of " + v.dump());
  }
  for (const auto& [id, g] : got)
    if (!want.count(id)) add(id, "run " + id + " (" + g.value("label", "") + ") unexpected");
  for (const std::string& id : differing)
    for (const fs::path& f : folders)
      if (fs::exists(f / "logs" / (id + ".log")))
        out += "--- " + (f / "logs" / (id + ".log")).string() + "\n" + read_text(f / "logs" / (id + ".log"));
  return out;
}

// Writes `text` as d/c.json, runs `vpbench compare` into d/out and returns
// the records it wrote.
std::vector<json> compare_records(const fs::path& d, const std::string& text) {
  fs::remove_all(d / "out");
  write_text(d / "c.json", text);
  EXPECT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "out").string() + " -q"), 0);
  return read_records((d / "out" / "results.jsonl").string(), false).records;
}

TEST(Campaign, ExpandsSweepsAndSeeds) {
  auto d = temp_dir();
  write_text(d / "c.json", tiny_campaign());
  Campaign c = read_campaign((d / "c.json").string());
  ASSERT_EQ(c.instances.size(), 2u);
  ASSERT_EQ(c.solvers.size(), 3u);
  auto runs = expand_runs(c);
  // greedy and lambda-greedy are deterministic (one seed), annealing stochastic (two).
  EXPECT_EQ(runs.size(), 2u * (1 + 1 + 2));
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), runs.size());
  // Ids depend on what a run is, not on the file's location.
  fs::create_directories(d / "elsewhere");
  write_text(d / "elsewhere" / "c.json", tiny_campaign());
  auto runs2 = expand_runs(read_campaign((d / "elsewhere" / "c.json").string()));
  for (std::size_t k = 0; k < runs.size(); ++k) EXPECT_EQ(runs[k].id, runs2[k].id);

  write_text(d / "sweep.json", det_campaign());
  Campaign s = read_campaign((d / "sweep.json").string());
  EXPECT_EQ(s.rcc, (std::vector<double>{0.96, 0.98, 1.0}));
  ASSERT_EQ(s.solvers.size(), 5u);
  EXPECT_EQ(s.solvers[1].label, "lambda-greedy[lambda=0]");
  EXPECT_EQ(s.solvers[3].params, (std::vector<std::string>{"lambda=2"}));
  EXPECT_EQ(expand_runs(s).size(), 3u * 5u * 3u);

  // A solver entry's own time limit applies to its runs only: their ids
  // change, the other runs' do not.
  std::string own = tiny_campaign();
  own.replace(own.find(R"({"solver": "annealing"})"), 23, R"({"solver": "annealing", "time_limit": 5})");
  write_text(d / "own.json", own);
  Campaign o = read_campaign((d / "own.json").string());
  const auto own_runs = expand_runs(o);
  ASSERT_EQ(own_runs.size(), runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool annealing = o.solvers[own_runs[k].solver].solver == "annealing";
    EXPECT_EQ(time_limit_of(o, own_runs[k]), annealing ? 5.0 : 0.3);
    EXPECT_EQ(own_runs[k].id == runs[k].id, !annealing) << k;
  }
}

TEST(Campaign, BadFilesGiveClearErrors) {
  auto d = temp_dir();
  struct Case {
    std::string text, expect;
  } cases[] = {
      {"", "JSON"},
      {"[1, 2", "JSON"},
      {R"({"format": "vpbench-campaign/2", "name": "x"})", "vpbench-campaign/1"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": []})", "instances"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instnces": []})", "unknown key \"instnces\""},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "gredy"}]})",
       "solvers[0].solver"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "lambda-greedy", "params": {"lambda": -3}}]})",
       "solvers[0].params"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "rcc": 0})",
       "rcc"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "rcc": 1.5})",
       "rcc"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"file": "nope.vpi"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].file"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"file": "none*.vpi"}], "solvers": [{"solver": "greedy"}]})",
       "no file matches"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}, {"scene": "cube", "views": "sphere:9"}], "solvers": [{"solver": "greedy"}]})",
       "two instances are named"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "mesh": "a.ply"}], "solvers": [{"solver": "greedy"}]})",
       "exactly one of"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "seeds": [1, 1]})",
       "duplicated seed"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "time_limit": -1})",
       "time_limit"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "costs": "unit"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].costs"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"file": "a.vpi", "costs": "free"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].costs"},
      // What an extraction or a tour would refuse is refused before the first run.
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "nowhere"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].scene"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "views": "sphere:-3"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].views"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "views": "spiral:9"}], "solvers": [{"solver": "greedy"}]})",
       "unknown generator"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "views": "file:no-such.csv"}], "solvers": [{"solver": "greedy"}]})",
       "no-such.csv"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube", "camera": "hfov=0"}], "solvers": [{"solver": "greedy"}]})",
       "instances[0].camera"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "tour": {"planner": "rrt"}})",
       "tour.planner"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "tour": {"objective": "max"}})",
       "tour.objective"},
      {R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}], "solvers": [{"solver": "greedy"}], "tour": {"start": "1,2"}})",
       "tour.start"},
  };
  for (const auto& c : cases) {
    write_text(d / "bad.json", c.text);
    try {
      read_campaign((d / "bad.json").string());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find((d / "bad.json").string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // Optional absent sources are skipped, saying so.
  write_text(d / "opt.json", R"({"format": "vpbench-campaign/1", "name": "x",
    "instances": [{"scene": "cube"}, {"mesh": "absent/*.ply", "optional": true}], "solvers": [{"solver": "greedy"}]})");
  Campaign c = read_campaign((d / "opt.json").string());
  EXPECT_EQ(c.instances.size(), 1u);
  ASSERT_EQ(c.skipped.size(), 1u);
  EXPECT_NE(c.skipped[0].find("optional, skipped"), std::string::npos);
  // The CLI: exit 2, nothing written.
  EXPECT_EQ(run_cmd(vpbench() + " compare " + (d / "bad.json").string() + " -o " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Campaign, TinyCampaignEndToEnd) {
  auto d = temp_dir();
  fs::remove_all(d / "out");
  write_text(d / "c.json", tiny_campaign());
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "out").string()), 0);
  auto recs = read_records((d / "out" / "results.jsonl").string(), false).records;
  ASSERT_EQ(recs.size(), 8u);
  Campaign c = read_campaign((d / "c.json").string());
  std::set<std::pair<std::string, std::uint64_t>> annealing_seeds;
  for (const auto& r : recs) {
    EXPECT_EQ(r["campaign"], "tiny");
    EXPECT_EQ(r["campaign_hash"], c.hash);
    // OPTIMAL where the reduced cube12 is one-view components, each its own
    // proof (the certified bound then equals the objective).
    EXPECT_TRUE(r["status"] == "FEASIBLE" || r["status"] == "TIME_LIMIT" ||
                (r["status"] == "OPTIMAL" && r["certified_bound"] == r["objective"]))
        << r.dump();
    EXPECT_DOUBLE_EQ(r["coverage"].get<double>(), 1.0);
    EXPECT_GT(r["memory_peak_mb"].get<double>(), 0);
    ASSERT_TRUE(r["solution"].is_string());
    // The recorded objective is the verifier's, recomputed here again.
    std::string inst_path =
        r["instance"] == "cube12" ? std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi" : "";
    if (inst_path.empty())
      for (const auto& e : fs::directory_iterator(d / "out" / "cache")) inst_path = e.path().string();
    Instance inst = read_instance(inst_path);
    EXPECT_EQ(r["instance_fingerprint"], inst.fingerprint());
    Solution sol = read_solution((d / "out" / r["solution"].get<std::string>()).string());
    Verdict v = verify(inst, sol);
    EXPECT_TRUE(v.ok);
    EXPECT_DOUBLE_EQ(v.objective, r["objective"].get<double>());
    EXPECT_EQ(sol.seed, r["seed"].get<std::uint64_t>());
    if (r["solver"] == "annealing")
      annealing_seeds.insert({r["instance"].get<std::string>(), r["seed"].get<std::uint64_t>()});
  }
  EXPECT_EQ(annealing_seeds.size(), 4u);
  // Extraction happened once and is cached.
  EXPECT_EQ(std::distance(fs::directory_iterator(d / "out" / "cache"), fs::directory_iterator{}), 1);
  // Running again resumes: nothing to do, the same records.
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "out").string() + " -q"), 0);
  EXPECT_EQ(read_records((d / "out" / "results.jsonl").string(), false).records.size(), 8u);
  // Another campaign into the same folder is refused.
  write_text(d / "other.json", det_campaign());
  EXPECT_EQ(run_cmd(vpbench() + " compare " + (d / "other.json").string() + " -o " + (d / "out").string() + " -q"), 2);

  // The report: Table 1 layout with every solver row and both instances.
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "rep").string() + " -q"), 0);
  std::string md = read_text(d / "rep" / "report.md");
  EXPECT_NE(md.find("| solver | cube | cube12 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| greedy |"), std::string::npos);
  EXPECT_NE(md.find("| annealing |"), std::string::npos);
  EXPECT_NE(read_text(d / "rep" / "table1.csv").find("1,cube12,greedy,greedy,1,1,"), std::string::npos);
  // runs.csv: a row per record with every scalar, as many cells as the
  // header (commas inside quoted cells not counted), parameters as k=v.
  std::istringstream runs(read_text(d / "rep" / "runs.csv"));
  std::string header, row;
  std::getline(runs, header);
  for (const char* col : {"views,", "wall_s,", "time_limit,", "params,", "certified_bound,", "training_best_objective"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  auto cells = [](const std::string& line) {
    std::size_t n = 1;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) ++n;
    }
    return n;
  };
  std::size_t rows = 0;
  while (std::getline(runs, row)) {
    ++rows;
    EXPECT_EQ(cells(row), cells(header)) << row;
  }
  EXPECT_EQ(rows, 8u);
  // The header says what the results are of; cells over seeds carry the
  // spread; the paired test against greedy is there.
  for (const char* row : {"| commit | ", "| host | ", "| time limit, s | ", "| seed | ",
                          "Paired sign test against greedy", "| annealing | 4 |"})
    EXPECT_NE(md.find(row), std::string::npos) << row << " in\n" << md;
  EXPECT_EQ(md.find("| machine | unknown |"), std::string::npos) << md;
  EXPECT_NE(md.find(" ± "), std::string::npos) << md;
  // The performance profile: from (1, 0), ratios >= 1, fractions in [0, 1].
  std::istringstream profile(read_text(d / "rep" / "plots" / "profile-objective.dat"));
  int points = 0;
  for (std::string line; std::getline(profile, line);) {
    std::istringstream l(line);
    double tau = 0, fraction = 0;
    if (line.empty() || line[0] == '#' || !(l >> tau >> fraction)) continue;
    ++points;
    EXPECT_GE(tau, 1.0) << line;
    EXPECT_GE(fraction, 0.0) << line;
    EXPECT_LE(fraction, 1.0) << line;
  }
  EXPECT_GT(points, 4);
  const bool gnuplot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  for (const char* plot : {"gap-rcc1", "box-gap-rcc1", "profile-objective"}) {
    EXPECT_TRUE(fs::exists(d / "rep" / "plots" / (std::string(plot) + ".gp"))) << plot;
    if (!gnuplot) continue;
    for (const char* ext : {".png", ".svg"}) {
      const fs::path f = d / "rep" / "plots" / (std::string(plot) + ext);
      ASSERT_TRUE(fs::exists(f)) << f;
      EXPECT_GT(fs::file_size(f), 1000u) << f;
    }
  }
}

// "costs": "unit" solves a file with every view cost 1 (OR-Library's unicost
// variant), named <stem>_unicost as in OPTIMA.tsv, from a copy in cache/; the
// file itself is not touched. Here the weighted optimum takes the three cheap
// columns (3) and the unicost optimum the one expensive column (1).
TEST(Campaign, UnitCostsSolveACopyWithEveryCostOne) {
  auto d = temp_dir();
  const std::string scp = "3 4\n5 1 1 1\n2 1 2\n2 1 3\n2 1 4\n";
  write_text(d / "tiny.txt", scp);
  const auto recs = compare_records(d, R"({"format": "vpbench-campaign/1", "name": "unit",
    "instances": [{"orlib": "tiny.txt", "name": "weighted"}, {"orlib": "tiny.txt", "costs": "unit"}],
    "solvers": [{"solver": "ilp-cbc"}, {"solver": "greedy"}], "time_limit": 20})");
  Campaign c = read_campaign((d / "c.json").string());
  ASSERT_EQ(c.instances.size(), 2u);
  EXPECT_EQ(c.instances[1].name, "tiny_unicost");
  EXPECT_NE(c.instances[0].key, c.instances[1].key);
  std::map<std::pair<std::string, std::string>, json> rec;
  for (const auto& r : recs) rec[{r["instance"].get<std::string>(), r["solver"].get<std::string>()}] = r;
  ASSERT_EQ(rec.size(), 4u);
  auto at = [&](const std::string& instance, const std::string& solver) { return rec[{instance, solver}]; };
  EXPECT_EQ(at("weighted", "ilp-cbc")["status"], "OPTIMAL");
  EXPECT_DOUBLE_EQ(at("weighted", "ilp-cbc")["objective"].get<double>(), 3);
  EXPECT_EQ(at("tiny_unicost", "ilp-cbc")["status"], "OPTIMAL");
  EXPECT_DOUBLE_EQ(at("tiny_unicost", "ilp-cbc")["objective"].get<double>(), 1);
  EXPECT_DOUBLE_EQ(at("tiny_unicost", "greedy")["objective"].get<double>(), 1);
  // The copy in cache/ is what was solved and verified; the source is unchanged.
  const std::string copy = instance_path(c.instances[1], (d / "out").string());
  ASSERT_TRUE(fs::exists(copy));
  Instance unit = read_instance(copy);
  for (double cost : unit.view_cost) EXPECT_EQ(cost, 1.0);
  EXPECT_EQ(at("tiny_unicost", "ilp-cbc")["instance_fingerprint"], unit.fingerprint());
  EXPECT_EQ(at("weighted", "ilp-cbc")["instance_fingerprint"], read_instance((d / "tiny.txt").string()).fingerprint());
  EXPECT_EQ(read_text(d / "tiny.txt"), scp);
}

// Every campaign the project ships parses: known keys, registered solvers,
// valid parameters. One whose sources are all under an absent ../shared is
// reported and skipped, as compare would say.
TEST(Campaign, ShippedCampaignFilesParse) {
  std::size_t parsed = 0;
  for (const auto& e : fs::directory_iterator(fs::path(VPBENCH_SOURCE_DIR) / "bench" / "campaigns")) {
    if (e.path().extension() != ".json") continue;
    try {
      Campaign c = read_campaign(e.path().string());
      EXPECT_FALSE(c.instances.empty()) << e.path();
      EXPECT_FALSE(c.solvers.empty()) << e.path();
      ++parsed;
    } catch (const InputError& err) {
      const std::string what = err.what();
      if (what.find("every source optional and absent") != std::string::npos)
        std::printf("skipped %s: its data (../shared) is absent\n", e.path().filename().c_str());
      else
        ADD_FAILURE() << what;
    }
  }
  EXPECT_GT(parsed, 0u);
}

TEST(Campaign, CrashHangAndMemoryAreRecordedNotFatal) {
  auto d = temp_dir();
  fs::remove_all(d / "out");
  // The grace is what a 0.3 s run that does not hang may take beyond its
  // limit to start and write its answer: 2 s, more under a sanitizer (the
  // test failed once with 1 s, its log lost, while the whole suite ran on
  // both cores: this is the likeliest cause).
  const double grace = 1 + test::time_scale();
  write_text(d / "c.json", tiny_campaign(", \"timeout_grace\": " + std::to_string(grace)));
  // A real abort in greedy's process and a real hang in lambda-greedy's.
  ASSERT_EQ(run_cmd("VPBENCH_FAULT=crash:greedy " + vpbench() + " compare " + (d / "c.json").string() + " -o " +
                    (d / "out").string()),
            0);
  // The hanging solver's own time limit (0.3 s) is what kills it, not the
  // campaign's (60 s; greedy answers at once, annealing has its own 0.3 s).
  std::string hang = tiny_campaign(", \"timeout_grace\": " + std::to_string(grace));
  hang.replace(hang.find(R"("time_limit": 0.3)"), 17, R"("time_limit": 60)");
  hang.replace(hang.find(R"("params": {"lambda": 1}})"), 24, R"("params": {"lambda": 1}, "time_limit": 0.3})");
  hang.replace(hang.find(R"({"solver": "annealing"})"), 23, R"({"solver": "annealing", "time_limit": 0.3})");
  write_text(d / "hang.json", hang);
  ASSERT_EQ(run_cmd("VPBENCH_FAULT=hang:lambda-greedy " + vpbench() + " compare " + (d / "hang.json").string() +
                    " -o " + (d / "out2").string()),
            0);
  std::map<std::string, json> rec;  // the whole record, printed when a check fails
  for (const auto& r : read_records((d / "out" / "results.jsonl").string(), false).records)
    rec[r["instance"].get<std::string>() + "/" + r["solver"].get<std::string>()] = r;
  EXPECT_EQ(rec["cube/greedy"]["status"], "CRASH") << rec["cube/greedy"].dump();
  EXPECT_EQ(rec["cube12/greedy"]["status"], "CRASH") << rec["cube12/greedy"].dump();
  EXPECT_EQ(rec["cube/lambda-greedy"]["status"], "FEASIBLE") << rec["cube/lambda-greedy"].dump();
  auto recs2 = read_records((d / "out2" / "results.jsonl").string(), false).records;
  ASSERT_EQ(recs2.size(), 8u);
  for (const auto& r : recs2) {
    if (r["solver"] == "lambda-greedy") {
      EXPECT_EQ(r["status"], "TIMEOUT") << r.dump();
      EXPECT_EQ(r["time_limit"], 0.3) << r.dump();
      EXPECT_LT(r["wall_s"].get<double>(), 0.3 * 1.1 + grace + 2 * test::time_scale()) << r.dump();
    } else {
      EXPECT_NE(r["status"], "TIMEOUT") << r.dump();
    }
  }
  // An answer that does not hold what it claims: the campaign's verifier says INVALID.
  ASSERT_EQ(run_cmd("VPBENCH_FAULT=invalid:greedy " + vpbench() + " compare " + (d / "c.json").string() + " -o " +
                    (d / "out4").string()),
            0);
  for (const auto& r : read_records((d / "out4" / "results.jsonl").string(), false).records) {
    if (r["solver"] == "greedy") {
      EXPECT_EQ(r["status"], "INVALID") << r.dump();
      EXPECT_NE(r["message"].get<std::string>().find("cover"), std::string::npos) << r.dump();
    } else {
      EXPECT_NE(r["status"], "INVALID");
    }
  }
  // A memory limit below what the process needs: MEMORY, and the campaign goes on.
  write_text(d / "m.json", tiny_campaign(R"(, "memory_limit_mb": 2)"));
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "m.json").string() + " -o " + (d / "out3").string()), 0);
  auto recs3 = read_records((d / "out3" / "results.jsonl").string(), false).records;
  ASSERT_EQ(recs3.size(), 8u);
  for (const auto& r : recs3) EXPECT_EQ(r["status"], "MEMORY") << r.dump();
  // The report lists the failures.
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "rep").string() + " --no-plots -q"),
            0);
  EXPECT_NE(read_text(d / "rep" / "report.md").find("| CRASH | terminated by signal 6"), std::string::npos);
}

// A campaign grows in its folder: added seeds and solvers run, the recorded
// runs are kept and not run again; what would change a recorded run's
// meaning (iteration limit, a renamed label) or another campaign is refused.
TEST(Campaign, CampaignsGrowInTheirFolder) {
  auto d = temp_dir();
  const std::string out = (d / "out").string();
  auto campaign = [&](const std::string& name, const std::string& solvers, const std::string& seeds,
                      const std::string& extra) {
    return R"({"format": "vpbench-campaign/1", "name": ")" + name +
           R"(", "instances": [{"scene": "cube", "views": "sphere:40"}], "solvers": [)" + solvers + R"(], "seeds": )" +
           seeds + R"(, "time_limit": 5, "iteration_limit": 50)" + extra + "}";
  };
  write_text(d / "c1.json", campaign("grow", R"({"solver": "greedy"}, {"solver": "annealing"})", "[1]", ""));
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c1.json").string() + " -o " + out + " -q"), 0);
  ASSERT_EQ(read_records(out + "/results.jsonl", false).records.size(), 2u);
  // One seed and one solver more: three new runs, the two recorded kept.
  write_text(
      d / "c2.json",
      campaign("grow", R"({"solver": "greedy"}, {"solver": "annealing"}, {"solver": "local-search"})", "[1, 2]", ""));
  ASSERT_EQ(run_cmd("(" + vpbench() + " compare " + (d / "c2.json").string() + " -o " + out + " 2> " +
                    (d / "c2.log").string() + ")"),
            0);
  EXPECT_NE(read_text(d / "c2.log").find("2 already recorded, 3 to do"), std::string::npos) << read_text(d / "c2.log");
  const auto recs = read_records(out + "/results.jsonl", false).records;
  EXPECT_EQ(recs.size(), 5u);
  std::set<std::string> ids;
  for (const auto& r : recs) ids.insert(r["run_id"].get<std::string>());
  EXPECT_EQ(ids.size(), 5u);
  EXPECT_EQ(run_cmd(vpbench() + " report " + out + " -o " + (d / "rep").string() + " --no-plots -q"), 0);
  // Refused, exit 2, nothing run: another campaign, another iteration limit, a renamed label.
  struct Case {
    std::string text, expect;
  } refused[] = {
      {campaign("other", R"({"solver": "greedy"})", "[1]", ""), "holds results of campaign 'grow'"},
      {R"({"format": "vpbench-campaign/1", "name": "grow", "instances": [{"scene": "cube", "views": "sphere:40"}],
          "solvers": [{"solver": "greedy"}], "seeds": [1], "time_limit": 5, "iteration_limit": 60})",
       "iteration_limit"},
      {campaign("grow", R"({"solver": "greedy", "label": "chvatal"})", "[1]", ""), "now calls it"},
  };
  for (const auto& c : refused) {
    write_text(d / "bad.json", c.text);
    const std::string log = (d / "bad.log").string();
    EXPECT_EQ(run_cmd("(" + vpbench() + " compare " + (d / "bad.json").string() + " -o " + out + " 2> " + log + ")"), 2)
        << c.text;
    EXPECT_NE(read_text(log).find(c.expect), std::string::npos) << read_text(log);
  }
  EXPECT_EQ(read_records(out + "/results.jsonl", false).records.size(), 5u);
}

// Two executions of one run that both answered are the same result even
// when one had to rerun a stalled solver child and says so in its message
// (seen under ASan: CBC's child asleep, rerun, optimal 6 both times); a
// failed run's message is its outcome and stays.
TEST(Campaign, OutcomeFieldsLeaveOutAnAnsweredRunsWarnings) {
  const json quiet = {{"run_id", "x"}, {"status", "OPTIMAL"}, {"objective", 6}, {"message", ""}, {"time_s", 0.1}};
  json warned = quiet;
  warned["message"] = "CBC's process ended early (stalled: asleep for 10 s without CPU time) and was run once more";
  warned["time_s"] = 10.9;
  EXPECT_EQ(outcome_fields(quiet), outcome_fields(warned));
  json failed = quiet, other = quiet;
  failed["status"] = other["status"] = "ERROR";
  other["message"] = "exit status 3: internal error";
  EXPECT_NE(outcome_fields(failed), outcome_fields(other));
}

TEST(Campaign, SigkillAndResumeLosesAndDuplicatesNothing) {
  auto d = temp_dir();
  fs::remove_all(d / "killed");
  const auto ref = reference_run(d);
  ASSERT_EQ(ref.size(), 45u);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> ms(50, 900);
  int kills = 0;
  for (int attempt = 0; attempt < 6; ++attempt) {
    pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::string out = (d / "killed").string(), camp = (d / "c.json").string();
      ::execl(VPBENCH_BINARY, "vpbench", "compare", camp.c_str(), "-o", out.c_str(), "-q", nullptr);
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(ms(rng)));
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      ++kills;
    }
  }
  EXPECT_GE(kills, 1);
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "killed").string() + " -q"), 0);
  auto got = by_run(read_records((d / "killed" / "results.jsonl").string(), false).records);
  EXPECT_EQ(record_differences(got, ref, {d / "killed", d / "ref"}), "");
}

TEST(Campaign, EmittedJobsThroughParallelMergeToTheDirectRun) {
  auto d = temp_dir();
  fs::remove_all(d / "jobs");
  const auto ref = reference_run(d);
  std::string jobs = (d / "jobs.txt").string(), slurm = (d / "array.sh").string();
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "jobs").string() +
                    " --emit-jobs " + jobs + " --emit-slurm " + slurm + " -q"),
            0);
  std::string lines = read_text(jobs);
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 45);
  std::string script = read_text(slurm);
  EXPECT_NE(script.find("#SBATCH --array=0-44"), std::string::npos);
  EXPECT_NE(script.find("${RUNS[$SLURM_ARRAY_TASK_ID]}"), std::string::npos);
  // Five jobs done, then the campaign emitted again: only the 40 pending
  // runs (their records are shards, not results.jsonl).
  ASSERT_EQ(run_cmd("head -n 5 " + jobs + " | sh"), 0);
  const std::string pending = (d / "pending.txt").string();
  ASSERT_EQ(run_cmd(vpbench() + " compare " + (d / "c.json").string() + " -o " + (d / "jobs").string() +
                    " --emit-jobs " + pending + " -q"),
            0);
  lines = read_text(pending);
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 40);
  // GNU parallel is the engine when installed (README set-up installs it);
  // otherwise the same lines run one by one through sh.
  bool have_parallel = std::system("command -v parallel >/dev/null 2>&1") == 0;
  if (have_parallel)
    ASSERT_EQ(run_cmd("parallel --will-cite -j2 --joblog " + (d / "joblog").string() + " < " + pending), 0);
  else
    ASSERT_EQ(run_cmd("sh " + pending), 0);
  std::string merged = (d / "merged.jsonl").string();
  ASSERT_EQ(run_cmd(vpbench() + " merge " + (d / "jobs").string() + " -o " + merged), 0);
  EXPECT_EQ(record_differences(by_run(read_records(merged, false).records), ref, {d / "jobs", d / "ref"}), "");
  if (!have_parallel) GTEST_SKIP() << "GNU parallel absent: jobs ran through sh (install the Debian package parallel)";
}

TEST(Campaign, MergeRejectsDuplicatesAndMixedVersions) {
  auto d = temp_dir();
  json a = {{"format", "vpbench-record/1"},
            {"run_id", "aaaa"},
            {"commit", "c1"},
            {"campaign", "tiny"},
            {"campaign_hash", "h"},
            {"instance", "cube"},
            {"solver", "greedy"},
            {"label", "greedy"},
            {"status", "FEASIBLE"},
            {"rcc", 1.0},
            {"seed", 1},
            {"objective", 5.0},
            {"views", 5},
            {"coverage", 1.0},
            {"lower_bound", nullptr},
            {"time_s", 0.1},
            {"time_to_best_s", 0.1},
            {"wall_s", 0.2},
            {"solution", "solutions/aaaa.json"}};
  json b = a;
  b["run_id"] = "bbbb";
  write_text(d / "1.jsonl", a.dump() + "\n");
  write_text(d / "2.jsonl", a.dump() + "\n" + b.dump() + "\n");
  EXPECT_THROW(merge_records({(d / "1.jsonl").string(), (d / "2.jsonl").string()}), InputError);
  b["commit"] = "c2";
  write_text(d / "3.jsonl", b.dump() + "\n");
  try {
    merge_records({(d / "1.jsonl").string(), (d / "3.jsonl").string()});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mixed"), std::string::npos);
  }
  b["commit"] = "c1";
  b["campaign"] = "another";
  write_text(d / "4.jsonl", b.dump() + "\n");
  EXPECT_THROW(merge_records({(d / "1.jsonl").string(), (d / "4.jsonl").string()}), InputError);
  // The same campaign grown (its definition's hash changed, its name not) merges.
  b["campaign"] = a.value("campaign", "");
  b["campaign_hash"] = "grown";
  write_text(d / "5.jsonl", b.dump() + "\n");
  EXPECT_EQ(merge_records({(d / "1.jsonl").string(), (d / "5.jsonl").string()}).size(), 2u);
  // A torn last line (a kill mid-write) is dropped, and cut off with repair.
  write_text(d / "torn.jsonl", a.dump() + "\n" + b.dump().substr(0, 20));
  RecordFile rf = read_records((d / "torn.jsonl").string(), true);
  EXPECT_EQ(rf.records.size(), 1u);
  EXPECT_EQ(rf.dropped_partial, 1u);
  EXPECT_EQ(read_text(d / "torn.jsonl"), a.dump() + "\n");
  write_text(d / "garbage.jsonl", "{\"x\": 1}\n");
  EXPECT_THROW(read_records((d / "garbage.jsonl").string(), false), InputError);
  // Fields of the wrong type are errors at their line (a fuzz finding: a
  // numeric "instance" used to escape as a JSON type error from the sort).
  json wrong = a;
  wrong["instance"] = 7.0;
  write_text(d / "wrong.jsonl", a.dump() + "\n" + wrong.dump() + "\n");
  try {
    read_records((d / "wrong.jsonl").string(), false);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\"instance\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

TEST(Campaign, TourStageRecordsLengthAndCoveragePerMetre) {
  auto d = test::temp_dir();
  auto recs = compare_records(d, std::string(R"({"format": "vpbench-campaign/1", "name": "tours",
    "instances": [{"file": ")") + VPBENCH_SOURCE_DIR +
                                     R"(/instances/knot-small-sphere40.vpi", "name": "knot40"}],
    "solvers": [{"solver": "greedy"}, {"solver": "lambda-greedy"}], "rcc": 0.95, "time_limit": 5,
    "tour": {"robots": 2, "budget": 30, "metres_per_unit": 1}})");
  ASSERT_EQ(recs.size(), 2u);
  for (const auto& r : recs) {
    ASSERT_TRUE(r.contains("tour")) << r.dump();
    const json& t = r["tour"];
    EXPECT_EQ(t["status"], "OK") << t.dump();
    EXPECT_EQ(t["robots"], 2);
    EXPECT_EQ(t["views"], r["views"]);
    EXPECT_GT(t["total_length"].get<double>(), 0);
    EXPECT_GE(t["total_length"].get<double>(), t["max_length"].get<double>());
    EXPECT_NEAR(t["final_coverage"].get<double>(), r["coverage"].get<double>(), 1e-9);
    EXPECT_LE(t["coverage_within_budget"].get<double>(), t["final_coverage"].get<double>());
    EXPECT_TRUE(fs::exists(d / "out" / t["file"].get<std::string>()));
  }
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "rep").string() + " --no-plots -q"),
            0);
  EXPECT_NE(test::read_text(d / "rep" / "report.md").find("## Tours"), std::string::npos);
  // A bad tour setting is refused when the campaign is read.
  test::write_text(d / "bad.json", R"({"format": "vpbench-campaign/1", "name": "x", "instances": [{"scene": "cube"}],
    "solvers": [{"solver": "greedy"}], "tour": {"robts": 2}})");
  EXPECT_THROW(read_campaign((d / "bad.json").string()), InputError);
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// Instances with their own rcc (Kaba's two groups): each rcc's tables have
// the columns of the instances run there, not empty columns of the others.
TEST(Report, TablesHaveTheColumnsOfTheInstancesRunAtTheirRcc) {
  auto d = test::temp_dir();
  const std::string dir = std::string(VPBENCH_SOURCE_DIR) + "/instances/";
  compare_records(d, R"({"format": "vpbench-campaign/1", "name": "groups", "instances": [
    {"file": ")" + dir + R"(cube-sphere12.vpi", "name": "cube12", "rcc": 0.99},
    {"file": ")" + dir + R"(knot-small-sphere40.vpi", "name": "knot40", "rcc": 1.0}],
    "solvers": [{"solver": "greedy"}], "time_limit": 10})");
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "rep").string() + " --no-plots -q"),
            0);
  const std::string md = test::read_text(d / "rep" / "report.md");
  EXPECT_NE(md.find("## Views used at rcc = 0.99 (Kaba Table 1 layout)\n\n| solver | cube12 |\n"), std::string::npos)
      << md;
  EXPECT_NE(md.find("## Views used at rcc = 1 (Kaba Table 1 layout)\n\n| solver | knot40 |\n"), std::string::npos)
      << md;

  // The same tables as LaTeX booktabs and as CSV files.
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "tex").string() +
                    " --no-plots --format tex -q"),
            0);
  const std::string tex = test::read_text(d / "tex" / "report-tables.tex");
  EXPECT_NE(tex.find("\\caption{Views used at rcc = 0.99 (Kaba Table 1 layout)}\n\\begin{tabular}{lr}\n\\toprule\n"
                     "solver & cube12 \\\\\n\\midrule\n"),
            std::string::npos)
      << tex;
  EXPECT_EQ(std::count(tex.begin(), tex.end(), '{'), std::count(tex.begin(), tex.end(), '}')) << tex;
  EXPECT_EQ(tex.find("| "), std::string::npos) << tex;
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "csv").string() +
                    " --no-plots --format csv -q"),
            0);
  const fs::path views = d / "csv" / "tables" / "02-views-used-at-rcc-0-99-kaba-table-1-layout.csv";
  ASSERT_TRUE(fs::exists(views));
  EXPECT_EQ(test::read_text(views).rfind("solver,cube12\ngreedy,", 0), 0u) << test::read_text(views);
  EXPECT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "x").string() + " --format html -q"),
            2);
}

TEST(Campaign, RlBestDuringTrainingIsVerifiedAndReported) {
  auto d = test::temp_dir();
  const auto recs = compare_records(d, std::string(R"({"format": "vpbench-campaign/1", "name": "rl",
    "instances": [{"file": ")") + VPBENCH_SOURCE_DIR +
                                           R"(/instances/knot-small-sphere40.vpi", "name": "knot40"}],
    "solvers": [{"solver": "greedy"}, {"solver": "rl-sarsa", "params": {"episodes": 300}}], "rcc": 0.99, "time_limit": 10})");
  double greedy = 0, best = 0;
  for (const auto& r : recs) {
    if (r["solver"] == "greedy") greedy = r["objective"].get<double>();
    if (r["solver"] != "rl-sarsa") continue;
    ASSERT_TRUE(r.contains("best_during_training")) << r.dump();
    EXPECT_TRUE(r["best_during_training"]["verified"].get<bool>());
    best = r["best_during_training"]["objective"].get<double>();
    // Its own time, within the run's; the record's time to best is the plan's.
    EXPECT_GT(r["best_during_training"]["time_s"].get<double>(), 0);
    EXPECT_LE(r["best_during_training"]["time_s"].get<double>(), r["time_s"].get<double>());
  }
  EXPECT_GT(best, 0);
  EXPECT_LE(best, greedy);  // Kaba: at least as good as greedy
  ASSERT_EQ(run_cmd(vpbench() + " report " + (d / "out").string() + " -o " + (d / "rep").string() + " --no-plots -q"),
            0);
  const std::string md = test::read_text(d / "rep" / "report.md");
  EXPECT_NE(md.find("| rl-sarsa (best in training) |"), std::string::npos);
  EXPECT_EQ(md.find("nan"), std::string::npos) << md;

  // The same records as an SQLite database: a row per record with its
  // training best, every trace point of every solution, the instance.
  const fs::path db = d / "runs.db";
  ASSERT_EQ(run_cmd(vpbench() + " export " + (d / "out").string() + " --sqlite " + db.string() + " -q"), 0);
  std::size_t points = 0;
  for (const auto& r : recs)
    points += read_solution((d / "out" / r["solution"].get<std::string>()).string()).trace.size();
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.string().c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  auto count = [&](const char* sql) {
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(h, sql, -1, &st, nullptr), SQLITE_OK) << sql;
    const std::int64_t n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
    sqlite3_finalize(st);
    return n;
  };
  EXPECT_EQ(count("SELECT COUNT(*) FROM runs"), static_cast<std::int64_t>(recs.size()));
  EXPECT_EQ(count("SELECT COUNT(*) FROM runs WHERE solver = 'rl-sarsa' AND training_best_time_s > 0"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM runs WHERE typeof(objective) = 'real' AND typeof(seed) = 'integer'"),
            static_cast<std::int64_t>(recs.size()));
  EXPECT_EQ(count("SELECT COUNT(*) FROM traces"), static_cast<std::int64_t>(points));
  EXPECT_EQ(count("SELECT runs FROM instances WHERE instance = 'knot40'"), 2);
  sqlite3_close(h);
  // A folder without records, or an output that cannot be written: exit 2,
  // nothing left behind.
  fs::create_directories(d / "empty");
  EXPECT_EQ(run_cmd(vpbench() + " export " + (d / "empty").string() + " --sqlite " + (d / "e.db").string() + " -q"), 2);
  EXPECT_EQ(run_cmd(vpbench() + " export " + (d / "out").string() + " --sqlite /proc/runs.db -q"), 2);
  for (const auto& e : fs::directory_iterator(d)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "e.db"));
}

}  // namespace
}  // namespace vp
