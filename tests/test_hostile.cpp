// Hostile inputs (tests/bad/ and files made here), one or more per class of
// docs/reliability.md's threat model: each must end with exit 2 and a message
// naming the file (and the position where there is one), leave no output
// behind, and write nothing outside the output folder.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <sys/wait.h>
#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <thread>

#include "test_util.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;

std::string bad(const std::string& name) { return std::string(VPBENCH_SOURCE_DIR) + "/tests/bad/" + name; }

// Runs a vpbench command line; returns the exit status and its stderr.
std::pair<int, std::string> run_capture(const std::string& args) {
  const fs::path err = test::temp_dir() / "hostile-stderr.txt";
  const int st = std::system((test::vpbench() + " " + args + " > /dev/null 2> " + err.string()).c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, test::read_text(err)};
}

TEST(Hostile, CampaignNamesThatWouldEscapeOrInjectAreRefused) {
  const fs::path dir = test::temp_dir() / "hostile-names";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* file :
       {"campaign-newline-name.json", "campaign-escaping-name.json", "campaign-absolute-name.json"}) {
    const auto [rc, err] = run_capture("compare " + bad(file) + " -o " + (dir / "out").string() + " --emit-slurm " +
                                       (dir / "job.sbatch").string());
    EXPECT_EQ(rc, 2) << file << ": " << err;
    EXPECT_NE(err.find(file), std::string::npos) << "names the file: " << err;
    EXPECT_NE(err.find("name"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir / "job.sbatch")) << file;
    EXPECT_FALSE(fs::exists(dir / "out")) << file;
  }
  EXPECT_FALSE(fs::exists(fs::path(VPBENCH_SOURCE_DIR).parent_path() / "ESCAPED-cache"));
  EXPECT_FALSE(fs::exists("INJECTED"));
}

TEST(Hostile, WrongTypesAreRefusedWithTheirPlace) {
  {
    const auto [rc, err] = run_capture("compare " + bad("campaign-optional-string.json") + " --list");
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("optional"), std::string::npos) << err;
  }
  {
    const auto [rc, err] = run_capture("verify " + std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi " +
                                       bad("solution-number-overflow.json"));
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("byte"), std::string::npos) << "a position: " << err;
  }
  {
    const fs::path out = test::temp_dir() / "merged-bad.jsonl";
    const auto [rc, err] = run_capture("merge " + bad("records-unknown-status.jsonl") + " -o " + out.string());
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("line 1"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Hostile, DeepJsonIsRefusedNotAStackOverflow) {
  const fs::path deep = test::temp_dir() / "deep.json";
  test::write_text(deep, std::string(150000, '[') + std::string(150000, ']'));
  for (const std::string& cmd :
       {"verify " + std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi " + deep.string(),
        "compare " + deep.string() + " --list"}) {
    const auto [rc, err] = run_capture(cmd);
    EXPECT_EQ(rc, 2) << cmd << ": " << err;
    EXPECT_NE(err.find("deeper"), std::string::npos) << err;
  }
}

TEST(Hostile, SpecialFilesDoNotHang) {
  const fs::path fifo = test::temp_dir() / "hostile.fifo";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto [rc, err] = run_capture("info " + fifo.string());
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("regular file"), std::string::npos) << err;
  const auto [rc2, err2] = run_capture("info /dev/zero");
  EXPECT_EQ(rc2, 2) << err2;
}

TEST(Hostile, GzipBombStopsAtTheMemoryLimit) {
  const fs::path bomb = test::temp_dir() / "bomb.txt.gz";
  gzFile f = gzopen(bomb.c_str(), "wb9");
  ASSERT_TRUE(f);
  const std::string zeros(1 << 20, '0');
  for (int k = 0; k < 200; ++k) gzwrite(f, zeros.data(), static_cast<unsigned>(zeros.size()));  // 200 MB of text
  gzclose(f);
  const auto [rc, err] = run_capture("--memory-limit 100 info " + bomb.string());
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("MB"), std::string::npos) << err;
}

// A tour is read as one path per robot: its errors name the tour file and
// the place, arrivals that go back are refused, and a tour of another
// instance too.
TEST(Hostile, TourErrorsNameTheTourFile) {
  const std::string inst = std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi";
  const std::string tour = bad("tour-decreasing-arrival.json");
  {
    const auto [rc, err] = run_capture("evaluate " + tour + " --instance " + inst);
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find(tour + ":tours[0].arrival[2]"), std::string::npos) << err;
    EXPECT_NE(err.find("never decrease"), std::string::npos) << err;
  }
  {
    // The same tour with its arrivals in order, evaluated on another instance.
    nlohmann::json t = nlohmann::json::parse(test::read_text(tour));
    auto& arrival = t["tours"][0]["arrival"];
    std::sort(arrival.begin(), arrival.end());
    const fs::path ok = test::temp_dir() / "tour-in-order.json";
    test::write_text(ok, t.dump());
    EXPECT_EQ(run_capture("evaluate " + ok.string() + " --instance " + inst).first, 0);
    const auto [rc, err] = run_capture("evaluate " + ok.string() + " --instance " + std::string(VPBENCH_SOURCE_DIR) +
                                       "/instances/knot-small-sphere40.vpi");
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find(ok.string() + ":instance_fingerprint"), std::string::npos) << err;
  }
}

TEST(Hostile, UnwritableOutputIsRefusedBeforeAnyWork) {
  const std::string inst = std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi";
  for (const char* out : {"/proc/vpbench-solution.json", "/nonexistent-folder/x.json"}) {
    const auto [rc, err] = run_capture("solve " + inst + " --solver exact --time-limit 100 -o " + out);
    EXPECT_EQ(rc, 2) << out << ": " << err;
    EXPECT_NE(err.find(out), std::string::npos) << err;
  }
  const fs::path camp = test::temp_dir() / "unwritable-campaign.json";
  test::write_text(camp, R"({"format": "vpbench-campaign/1", "name": "u", "instances": [{"scene": "cube"}],
                             "solvers": [{"solver": "greedy"}]})");
  const auto [rc, err] = run_capture("compare " + camp.string() + " -o /proc/vpbench-runs");
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("/proc/vpbench-runs"), std::string::npos) << err;
}

TEST(Hostile, AFullStderrIsNotACrash) {
  const fs::path out = test::temp_dir() / "full-stderr.json";
  const int st = std::system((test::vpbench() + " solve " + std::string(VPBENCH_SOURCE_DIR) +
                              "/instances/cube-sphere12.vpi --solver lagrangian -o " + out.string() + " 2>/dev/full")
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(st)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(st), 0);
  EXPECT_TRUE(fs::exists(out));
}

// A second campaign on a busy folder is refused at once, naming the holder;
// so is a merge into it; the first campaign completes.
TEST(Hostile, BusyResultFolderIsRefusedAtOnce) {
  const fs::path dir = test::temp_dir() / "busy";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path camp = dir / "c.json";
  test::write_text(camp, R"({"format": "vpbench-campaign/1", "name": "busy", "instances": [{"scene": "cube"}],
                             "solvers": [{"solver": "local-search"}], "time_limit": 3})");
  const std::string out = (dir / "out").string();
  std::thread first([&] { test::run_cmd(test::vpbench() + " compare " + camp.string() + " -o " + out + " -q"); });
  for (int k = 0; k < 100 && !fs::exists(fs::path(out) / "logs"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto t0 = std::chrono::steady_clock::now();
  const auto [rc, err] = run_capture("compare " + camp.string() + " -o " + out + " -q");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto [mrc, merr] = run_capture("merge " + out + " -o " + out + "/results.jsonl");
  first.join();
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("pid"), std::string::npos) << err;
  EXPECT_LT(seconds, 3.0 * test::time_scale()) << "refused at once, not after the run";
  EXPECT_EQ(mrc, 2) << merr;
  EXPECT_EQ(run_capture("merge " + out + " -o " + out + "/results.jsonl").first, 0) << "free once the campaign ended";
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// CLI conventions: a near-miss verb or option gets a suggestion, a negative
// seed is refused rather than wrapped, and "-o -" writes to standard output
// (a solution; a scene as binary PLY).
TEST(CliConventions, SuggestionsSeedsAndStdout) {
  {
    const auto [rc, err] = run_capture("solv");
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err.find("did you mean: solve"), std::string::npos) << err;
  }
  const std::string inst = std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi";
  {
    const auto [rc, err] = run_capture("solve " + inst + " --solver greedy --time-limt 3 -o x.json");
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err.find("did you mean: --time-limit"), std::string::npos) << err;
  }
  {
    const auto [rc, err] = run_capture("solve " + inst + " --solver greedy --seed -3 -o x.json");
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err.find("seed"), std::string::npos) << err;
  }
  const fs::path out = test::temp_dir() / "stdout-solution.json";
  ASSERT_EQ(std::system((test::vpbench() + " solve " + inst + " --solver greedy -q -o - > " + out.string()).c_str()),
            0);
  EXPECT_NE(test::read_text(out).find("vpbench-solution/1"), std::string::npos);
  const fs::path mesh = test::temp_dir() / "stdout-scene.ply";
  ASSERT_EQ(std::system((test::vpbench() + " scene cube -o - 2>/dev/null > " + mesh.string()).c_str()), 0);
  EXPECT_EQ(test::read_text(mesh).rfind("ply\nformat binary_little_endian", 0), 0u);
  EXPECT_FALSE(fs::exists("-"));
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// A sweep of 10^8 runs is refused from its count, before anything is
// expanded; a null inside a sweep is a position, not an internal error;
// weights that sum past the largest double are refused where they are read.
TEST(Hostile, RunawayCampaignsAndOverflowingWeightsAreBadInput) {
  {
    const auto [rc, err] = run_capture("compare " + bad("campaign-huge-sweep.json") + " --list");
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("100000000 runs"), std::string::npos) << err;
  }
  {
    const auto [rc, err] = run_capture("compare " + bad("campaign-null-in-sweep.json") + " --list");
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("params.t0[1]"), std::string::npos) << err;
  }
  std::string text = test::read_text(std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi");
  const std::size_t faces = text.find("\nfaces\n") + 7;
  const std::size_t second = text.find('\n', text.find('\n', faces) + 1);
  text.replace(faces, second - faces, "1e308\n1e308");
  const fs::path overflow = test::temp_dir() / "overflow.vpi";
  test::write_text(overflow, text);
  const fs::path out = test::temp_dir() / "overflow-solution.json";
  const auto [rc, err] = run_capture("solve " + overflow.string() + " --solver greedy -o " + out.string());
  EXPECT_EQ(rc, 2) << err;
  EXPECT_NE(err.find("sum to more than the largest double"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// A binary PLY cut at 60 % is refused from its header before assimp reads
// past its end; a glTF nested 100 000 deep crashes assimp, which runs in a
// child process: exit 2 naming the file, no crash, no output.
TEST(Hostile, MalformedMeshesAreBadInputNotCrashes) {
  const fs::path dir = test::temp_dir() / "meshes";
  fs::create_directories(dir);
  const fs::path whole = dir / "knot.ply", cut = dir / "knot-cut.ply", out = dir / "out.vpi";
  ASSERT_EQ(test::run_cmd(test::vpbench() + " scene knot -o " + whole.string()), 0);
  const std::string bytes = test::read_text(whole);
  test::write_text(cut, bytes.substr(0, bytes.size() * 6 / 10));
  {
    const auto [rc, err] = run_capture("extract " + cut.string() + " --views sphere:10 -o " + out.string());
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("knot-cut.ply:header"), std::string::npos) << err;
    EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  }
  std::string gltf = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [)";
  const int depth = 100000;
  for (int k = 0; k < depth - 1; ++k) gltf += "{\"children\": [" + std::to_string(k + 1) + "]},";
  gltf += "{}]}";
  const fs::path deep = dir / "deep.gltf";
  test::write_text(deep, gltf);
  {
    const auto [rc, err] = run_capture("extract " + deep.string() + " --views sphere:10 -o " + out.string());
    EXPECT_EQ(rc, 2) << err;
    EXPECT_NE(err.find("deep.gltf"), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vp
