// Resource limits: memory admission from header counts before allocating.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "instance/formats.hpp"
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
      (std::string(VPBENCH_BINARY) + " --memory-limit 64 extract --scene cube --views sphere:20 -q -o " + out).c_str());
  EXPECT_EQ(WEXITSTATUS(st), 0);
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace vp
