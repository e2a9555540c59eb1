// Resource limits: memory admission from header counts before allocating.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "solvers/reduce.hpp"
#include "solvers/solvers.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;

TEST(Limits, InstancesAboveTheMemoryLimitAreRefusedFromTheirCounts) {
  const std::string path = std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi";
  set_memory_limit_mb(0.05);  // the instance needs ~0.3 MB
  try {
    read_instance(path);
    ADD_FAILURE() << "accepted above the limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20259 nonzeros"), std::string::npos) << e.what();
  }
  set_memory_limit_mb(64);
  EXPECT_EQ(read_instance(path).nnz(), 20259u);
  set_memory_limit_mb(0);
  EXPECT_GT(memory_limit_bytes(), 1e8);  // the machine's available memory
}

// A reduced copy that would not fit in the memory limit is not built: the
// run goes on unreduced, says so in its solution, and is still verified.
TEST(Limits, ReductionThatDoesNotFitIsSkippedAndRecorded) {
  const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  RunOptions opt;
  opt.solver = "local-search";
  opt.time_limit = 1;
  set_memory_limit_mb(0.5 * reduction_bytes(inst) / 1048576.0);
  const Solution skipped = run_solver(inst, "knot-small", opt);
  set_memory_limit_mb(0);
  ASSERT_TRUE(skipped.extra.contains("reduction"));
  EXPECT_EQ(skipped.extra["reduction"].get<std::string>().rfind("skipped: the reduced copy would need", 0), 0u)
      << skipped.extra["reduction"];
  EXPECT_TRUE(verify(inst, skipped).ok);
  const Solution reduced = run_solver(inst, "knot-small", opt);
  EXPECT_EQ(reduced.extra.value("reduction", std::string()).rfind("skipped", 0), std::string::npos);
}

// A reduction that would take more than half the time limit (by its cost a
// nonzero) is skipped and recorded too: the solver keeps its time.
TEST(Limits, ReductionLongerThanHalfTheTimeIsSkippedAndRecorded) {
  const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  RunOptions opt;
  opt.solver = "local-search";
  opt.time_limit = 100e-9 * static_cast<double>(inst.nnz());  // the estimate: more than half of this limit
  const Solution skipped = run_solver(inst, "knot-small", opt);
  ASSERT_TRUE(skipped.extra.contains("reduction"));
  EXPECT_EQ(skipped.extra["reduction"].get<std::string>().rfind("skipped: reducing", 0), 0u)
      << skipped.extra["reduction"];
  EXPECT_TRUE(verify(inst, skipped).ok);
  opt.time_limit = 1;
  const Solution reduced = run_solver(inst, "knot-small", opt);
  EXPECT_EQ(reduced.extra.value("reduction", std::string()).rfind("skipped", 0), std::string::npos);
}

TEST(Limits, CliRefusesExtractionAboveTheLimitWithExitTwoAndNoOutput) {
  auto d = test::temp_dir();
  std::string out = (d / "x.vpi").string();
  int st = std::system(("VPBENCH_MEMORY_LIMIT_MB=5 " + std::string(VPBENCH_BINARY) + " extract --scene knot -q -o " +
                        out + " 2>" + (d / "err.txt").string())
                           .c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(test::read_text(d / "err.txt").find("above the memory limit of 5 MB"), std::string::npos)
      << test::read_text(d / "err.txt");
  st = std::system(
      (std::string(VPBENCH_BINARY) + " --memory-limit 1024 extract --scene cube --views sphere:20 -q -o " + out)
          .c_str());
  EXPECT_EQ(WEXITSTATUS(st), 0);
  EXPECT_TRUE(fs::exists(out));
}

// extract prints its peak-memory estimate (from a sample of the views)
// before the full cast; it must be within 20 % of the peak it reaches, and a
// limit between what is resident then and the estimate must refuse the run.
TEST(Limits, ExtractionEstimatesItsPeakAndRefusesAboveTheLimit) {
  auto d = test::temp_dir();
  const std::string out = (d / "x.vpb").string(), err = (d / "err.txt").string();
  const std::string cmd = std::string(VPBENCH_BINARY) + " extract --scene knot --detail 1.5 --views sphere:400 -o ";
  // The command's own peak, from wait4: RUSAGE_CHILDREN would be the largest
  // child of this test process so far, which may be another test's (a forked
  // solver child shares the test process's pages). The command line is built
  // before the fork: the child only execs, it does not allocate.
  const std::string line = cmd + out + " 2>" + err;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int st = 0;
  rusage ru{};
  ASSERT_EQ(::wait4(pid, &st, 0, &ru), pid);
  ASSERT_EQ(WEXITSTATUS(st), 0) << test::read_text(err);
  std::smatch m;
  const std::string text = test::read_text(err);
  ASSERT_TRUE(std::regex_search(text, m, std::regex("memory: about ([0-9]+) MB at the peak"))) << text;
  const double estimate_mb = std::stod(m[1]);
  const double peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
#ifndef __SANITIZE_ADDRESS__
  // (AddressSanitizer's shadow memory and quarantine of freed blocks are not
  // in the model: a sanitizer build checks the refusal below only.)
  EXPECT_NEAR(estimate_mb, peak_mb, 0.2 * peak_mb) << text;
#endif
  EXPECT_GT(estimate_mb, 60) << "the nonzeros should dominate: " << text;

  fs::remove(out);
  st = std::system(
      (cmd + out + " --memory-limit " + std::to_string(static_cast<int>(0.8 * estimate_mb)) + " 2>" + err).c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(test::read_text(err).find("from 16 sampled views"), std::string::npos) << test::read_text(err);
}

}  // namespace
}  // namespace vp
