#include "core/memory.hpp"

#include <fmt/format.h>

#include <malloc.h>
#include <sys/mman.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"

namespace vp {

namespace {
double g_limit_mb = 0;

double available_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return std::numeric_limits<double>::infinity();
}
}  // namespace

void set_memory_limit_mb(double mb) { g_limit_mb = mb; }

double memory_limit_bytes() {
  if (g_limit_mb > 0) return g_limit_mb * 1024.0 * 1024.0;
  if (const char* env = std::getenv("VPBENCH_MEMORY_LIMIT_MB")) {
    double mb = std::atof(env);
    if (mb > 0) return mb * 1024.0 * 1024.0;
  }
  return available_bytes();
}

void admit_memory(double bytes, const std::string& what, const std::string& file, const std::string& position) {
  const double limit = memory_limit_bytes();
  if (bytes <= limit) return;
  throw InputError(file, position,
                   fmt::format("{} needs about {:.3g} MB, above the memory limit of {:.3g} MB (available memory, or "
                               "--memory-limit / VPBENCH_MEMORY_LIMIT_MB)",
                               what, bytes / 1048576.0, limit / 1048576.0));
}

double resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return kb * 1024.0;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

void advise_huge_pages(const void* p, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto lo = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const auto hi = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (p && hi > lo) ::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace vp
