// The only translation unit that sees the build-time version stamp, so a new
// commit recompiles this file alone.
#include "cli/commands.hpp"
#include "vpbench_version.hpp"

namespace vp::cli {
const char* vpbench_version() { return VPBENCH_VERSION; }
const char* vpbench_commit() { return VPBENCH_GIT_COMMIT; }
}  // namespace vp::cli
