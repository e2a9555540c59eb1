// The vpbench command end to end, as a user runs it: exit statuses, messages
// and files left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <sys/wait.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/json.hpp"
#include "solvers/run_spec.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

struct CliRun {
  int status;
  std::string out;  // stdout + stderr
};

CliRun vpbench(const std::string& args, const std::filesystem::path& dir) {
  auto log = dir / "cmd.log";
  std::string cmd = std::string(VPBENCH_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(log);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

TEST(Cli, SceneExtractInfoConvertSolveVerify) {
  auto d = test::temp_dir();
  auto p = [&](const char* f) { return (d / f).string(); };
  ASSERT_EQ(vpbench("scene knot --detail 0.5 -o " + p("knot.ply"), d).status, 0);
  auto ex = vpbench("extract " + p("knot.ply") +
                        " --views sphere:80 --camera hfov=60,vfov=45,near=0.1,far=10,incidence=70 -o " + p("knot.vpi"),
                    d);
  ASSERT_EQ(ex.status, 0) << ex.out;
  EXPECT_NE(ex.out.find("nonzeros"), std::string::npos);
  auto info = vpbench("info " + p("knot.vpi"), d);
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_NE(info.out.find("views         80"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("coverable"), std::string::npos);
  ASSERT_EQ(vpbench("convert " + p("knot.vpi") + " " + p("knot.scp") + " --to orlib", d).status, 0);
  ASSERT_EQ(vpbench("convert " + p("knot.scp") + " " + p("back.vpi") + " --to vpi", d).status, 0);
  auto s =
      vpbench("solve " + p("knot.vpi") + " --solver lambda-greedy --param lambda=1 --rcc 0.99 -o " + p("l.json"), d);
  ASSERT_EQ(s.status, 0) << s.out;
  auto v = vpbench("verify " + p("knot.vpi") + " " + p("l.json"), d);
  EXPECT_EQ(v.status, 0) << v.out;
  EXPECT_NE(v.out.find("OK"), std::string::npos);
  // The same solution does not verify against another instance.
  auto other = vpbench("verify " + p("back.vpi") + " " + p("l.json"), d);
  EXPECT_EQ(other.status, 1) << other.out;
  EXPECT_NE(other.out.find("another instance"), std::string::npos) << other.out;
  auto terrain = vpbench("extract --scene terrain --detail 0.3 --views hemisphere:50 -o " + p("t.vpi"), d);
  EXPECT_EQ(terrain.status, 0) << terrain.out;
}

TEST(Cli, BadInputExitsTwoNamingTheFileAndLeavesNoOutput) {
  auto d = test::temp_dir();
  auto p = [&](const char* f) { return (d / f).string(); };
  test::write_text(d / "bad.txt", " 3 4\n 1 2 x 1\n");
  test::write_text(d / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 9999\nend_header\n1 2\n");
  struct Case {
    std::string args, must_mention;
  };
  const Case cases[] = {
      {"info " + p("bad.txt"), "line 2"},
      {"info " + p("missing.vpi"), "no such file"},
      {"info " + d.string(), "directory"},
      {"convert " + p("bad.txt") + " " + p("out.vpi"), "bad.txt"},
      {"extract " + p("bad.ply") + " -o " + p("out.vpi"), "bad.ply"},
      {"extract --scene knot --camera hfov=0 -o " + p("out.vpi"), "hfov"},
      {"extract --scene knot --camera near=5,far=1 -o " + p("out.vpi"), "near"},
      {"extract --scene knot --views sphere:-3 -o " + p("out.vpi"), "view count"},
      {"extract --scene nowhere -o " + p("out.vpi"), "unknown scene"},
      {"extract --scene knot --detail 0.3 --views sphere:20 -o " + p("no/such/dir/out.vpi"), "does not exist"},
      {"solve " + p("bad.txt") + " --solver greedy -o " + p("out.json"), "line 2"},
      {"scene knot -o " + p("out.xyz"), "extension"},
  };
  for (const auto& c : cases) {
    auto r = vpbench(c.args, d);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.must_mention), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(d / "out.vpi")) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d / "out.json")) << c.args;
  }
  for (const auto& e : std::filesystem::directory_iterator(d)) {
    auto name = e.path().filename().string();
    EXPECT_TRUE(name == "bad.txt" || name == "bad.ply") << "left behind: " << name;
  }
  // rcc outside (0, 1]
  ASSERT_EQ(vpbench("extract --scene cube --detail 0.25 --views sphere:20 -o " + p("c.vpi"), d).status, 0);
  auto r = vpbench("solve " + p("c.vpi") + " --solver greedy --rcc 1.5 -o " + p("out.json"), d);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("rcc"), std::string::npos);
}

TEST(Cli, HelpAndSolverListingTellTheTruth) {
  auto d = test::temp_dir();
  auto help = vpbench("--help", d);
  EXPECT_EQ(help.status, 0);
  for (const char* verb : {"demo", "scene", "extract", "info", "convert", "solvers", "solve", "verify"})
    EXPECT_NE(help.out.find(verb), std::string::npos) << verb;
  auto list = vpbench("solvers", d);
  EXPECT_EQ(list.status, 0);
  for (const char* s : {"greedy", "lambda-greedy", "alternating-lambda", "ilp-cbc"})
    EXPECT_NE(list.out.find(s), std::string::npos) << s;
  EXPECT_EQ(vpbench("frobnicate", d).status, 2);
}

// One table defines a run's options (solvers/run_spec.hpp): `solve --help`
// shows each of its flags, to_argv writes each one that is set, and a
// command line written by to_argv (as a campaign writes its runs') is the
// run it describes.
TEST(Cli, EveryRunOptionIsOneRowOfTheRunTable) {
  auto d = test::temp_dir();
  const auto help = vpbench("solve --help", d);
  RunSpec all;
  all.solver = "lambda-greedy";
  all.params = {"lambda=1"};
  all.rcc = 0.97;
  all.time_limit = 7.5;
  all.iteration_limit = 3;
  all.target = 2;
  all.seed = 42;
  all.reduce = false;
  all.improve = true;
  const std::vector<std::string> argv = to_argv(all);
  for (const auto& f : run_fields()) {
    EXPECT_NE(help.out.find(f.flag), std::string::npos) << f.flag << " missing from solve --help";
    EXPECT_NE(std::find(argv.begin(), argv.end(), f.flag), argv.end()) << f.flag << " not written by to_argv";
  }
  RunSpec plain;
  plain.solver = "greedy";
  EXPECT_EQ(to_argv(plain),
            (std::vector<std::string>{"--solver", "greedy", "--rcc", "1", "--time-limit", "60", "--seed", "1"}));

  ASSERT_EQ(vpbench("extract --scene cube --detail 0.25 --views sphere:20 -o " + (d / "c.vpi").string(), d).status, 0);
  RunSpec spec = all;
  std::string cmd = "solve " + (d / "c.vpi").string() + " -o " + (d / "s.json").string();
  for (const auto& w : to_argv(spec)) cmd += " '" + w + "'";
  const auto r = vpbench(cmd, d);
  ASSERT_EQ(r.status, 0) << cmd << "\n" << r.out;
  const auto sol = parse_json(test::read_text(d / "s.json"), "s.json");
  EXPECT_EQ(sol["solver"], "lambda-greedy");
  EXPECT_EQ(sol["rcc"], 0.97);
  EXPECT_EQ(sol["seed"], 42);
  EXPECT_EQ(sol["params"]["lambda"], 1.0) << sol["params"].dump();
  // Model files are parameters of the solvers that learn: for any other
  // solver they are unknown parameters, and --learning-log is refused.
  for (const auto& [flag, named] : {std::pair<std::string, std::string>{"--param save_model=", "save_model"},
                                    {"--param load_model=", "load_model"},
                                    {"--learning-log ", "--learning-log"}}) {
    const auto bad = vpbench("solve " + (d / "c.vpi").string() + " --solver greedy " + flag + (d / "m.json").string() +
                                 " -o " + (d / "t.json").string(),
                             d);
    EXPECT_EQ(bad.status, 2) << flag << "\n" << bad.out;
    EXPECT_NE(bad.out.find(named), std::string::npos) << bad.out;
    EXPECT_FALSE(std::filesystem::exists(d / "t.json"));
  }
  // A learning solver checks its file parameters before any work: an
  // unwritable model path or a missing model file is exit 2, nothing written.
  for (const std::string param :
       {"save_model=" + (d / "no-such-dir" / "m.json").string(), "load_model=" + (d / "missing.json").string()}) {
    const auto bad = vpbench("solve " + (d / "c.vpi").string() + " --solver rl-sarsa --param episodes=5 --param " +
                                 param + " -o " + (d / "t.json").string(),
                             d);
    EXPECT_EQ(bad.status, 2) << param << "\n" << bad.out;
    EXPECT_FALSE(std::filesystem::exists(d / "t.json")) << param;
  }
}

// A solver whose library works in a child process (CBC, Ipopt, Clp) still
// reports every 2 s while it waits: no run is silent until its end.
TEST(Cli, SolversInChildProcessesKeepTheHeartbeat) {
  auto d = test::temp_dir();
  ASSERT_EQ(vpbench("extract --scene knot --views sphere:300 -o " + (d / "k.vpi").string(), d).status, 0);
  const auto r = vpbench(
      "solve " + (d / "k.vpi").string() + " --solver ilp-cbc --rcc 0.99 --time-limit 5 -o " + (d / "s.json").string(),
      d);
  ASSERT_EQ(r.status, 0) << r.out;
  if (r.out.find("status optimal") != std::string::npos) GTEST_SKIP() << "CBC proved the optimum before a heartbeat";
  EXPECT_NE(r.out.find("CBC: branch and cut"), std::string::npos) << r.out;
}

// An RL agent training into a log (not a terminal) prints the framework's
// heartbeat line between its improvements: a long training is never silent.
TEST(Cli, RlTrainingKeepsTheHeartbeatInALog) {
  auto d = test::temp_dir();
  ASSERT_EQ(vpbench("extract --scene knot --views sphere:300 -o " + (d / "k.vpi").string(), d).status, 0);
  const auto r = vpbench("solve " + (d / "k.vpi").string() +
                             " --solver rl-td --param episodes=1000000 --time-limit 5 -o " + (d / "s.json").string(),
                         d);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("moving average"), std::string::npos) << r.out;
}

// Ctrl-C ends a run with its best cover so far, verified and written, and
// says so: status "interrupted", not the "feasible" of a completed run.
TEST(Cli, InterruptedRunSaysSo) {
  auto d = test::temp_dir();
  const std::string k = (d / "k.vpi").string(), s = (d / "s.json").string();
  ASSERT_EQ(vpbench("extract --scene knot --views sphere:100 -o " + k, d).status, 0);
  // The signal is sent once the run has printed its first line (its handler
  // is installed by then, also in a slow sanitizer build).
  const std::string log = (d / "solve.log").string();
  const std::string cmd = "sh -c '" + std::string(VPBENCH_BINARY) + " solve " + k +
                          " --solver local-search --time-limit 120 -o " + s + " 2> " + log +
                          " & pid=$!; i=0; while [ ! -s " + log +
                          " ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done;"
                          " sleep 1; kill -INT $pid; wait $pid'";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << rc;
  const auto sol = parse_json(test::read_text(d / "s.json"), "s.json");
  EXPECT_EQ(sol["status"], "interrupted");
  EXPECT_LT(sol["time_s"].get<double>(), 60.0);
  const auto v = vpbench("verify " + k + " " + s, d);
  EXPECT_EQ(v.status, 0) << v.out;
}

// `--help` tells the truth and docs/cli.md tells the same: every long option
// of every verb's help (or its short form) is in the verb's row of the
// table, apart from the two common ones the page names once.
// The shard jobs extract --emit-jobs writes run as they are (a shell
// here, GNU parallel or Slurm elsewhere) and join to the direct extraction.
TEST(Cli, SplitExtractionJobsRunAndJoinToTheDirectRun) {
  auto d = test::temp_dir();
  const std::string k = (d / "k.vpb").string(), direct = (d / "direct.vpb").string();
  ASSERT_EQ(vpbench("extract --scene knot --views sphere:60 -q -o " + direct, d).status, 0);
  const auto emitted = vpbench("extract --scene knot --views sphere:60 --shards 3 --emit-jobs " +
                                   (d / "jobs.txt").string() + " --emit-slurm " + (d / "job.sh").string() + " -o " + k,
                               d);
  ASSERT_EQ(emitted.status, 0) << emitted.out;
  EXPECT_FALSE(std::filesystem::exists(k)) << "emitting jobs extracts nothing";
  const std::string jobs = test::read_text(d / "jobs.txt");
  EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 3);
  EXPECT_NE(test::read_text(d / "job.sh").find("#SBATCH --array=0-2"), std::string::npos);
  ASSERT_EQ(std::system(("bash " + (d / "jobs.txt").string()).c_str()), 0);
  std::string parts;
  for (int i : {2, 0, 1}) parts += " " + (d / ("k.shard-" + std::to_string(i) + "-of-3.vpb")).string();
  const auto joined = vpbench("join" + parts + " -o " + k, d);
  ASSERT_EQ(joined.status, 0) << joined.out;
  EXPECT_EQ(test::read_text(k), test::read_text(direct));
  EXPECT_EQ(vpbench("join" + parts.substr(0, parts.rfind(' ')) + " -o " + (d / "x.vpb").string(), d).status, 2);
}

TEST(Cli, EveryOptionOfEveryVerbIsDocumented) {
  auto d = test::temp_dir();
  const std::string doc = test::read_text(std::filesystem::path(VPBENCH_SOURCE_DIR) / "docs" / "cli.md");
  std::map<std::string, std::string> rows;  // verb -> its table row(s)
  {
    std::istringstream in(doc);
    const std::regex row_re(R"(^\|\s*`([a-z-]+))");
    std::smatch m;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, m, row_re)) rows[m[1]] += line;
  }
  const std::string top = vpbench("--help", d).out;
  const std::string subs = top.substr(top.find("Subcommands:"));
  const std::regex verb_re(R"(\n  (\S+)  )"), opt_re(R"(^\s+((?:-[a-zA-Z],)?--[a-z][a-z0-9-]*))");
  std::vector<std::string> verbs;
  for (auto it = std::sregex_iterator(subs.begin(), subs.end(), verb_re); it != std::sregex_iterator(); ++it)
    verbs.push_back((*it)[1]);
  ASSERT_GE(verbs.size(), 15u);
  for (const auto& v : verbs) {
    ASSERT_TRUE(rows.count(v)) << "docs/cli.md has no row for " << v;
    std::istringstream help(vpbench(v + " --help", d).out);
    std::smatch m;
    for (std::string line; std::getline(help, line);) {
      if (!std::regex_search(line, m, opt_re)) continue;
      std::vector<std::string> names;
      std::string all = m[1], name;
      for (std::istringstream parts(all); std::getline(parts, name, ',');) names.push_back(name);
      if (names.back() == "--help" || names.back() == "--quiet" || names.back() == "--format") continue;
      bool found = false;
      for (const auto& n : names) {
        const std::regex word("`?" + n + "(?![a-z-])");
        found = found || std::regex_search(rows[v], word);
      }
      EXPECT_TRUE(found) << v << " " << names.back() << " is in --help but not in docs/cli.md";
    }
  }
}

}  // namespace
}  // namespace vp
