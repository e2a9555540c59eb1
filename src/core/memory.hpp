// Memory admission: before allocating for an instance or an extraction, the
// readers estimate the bytes from the header counts and refuse, with a clear
// InputError, above the limit, rather than dying in the allocator. The limit
// is `vpbench --memory-limit MB`, else VPBENCH_MEMORY_LIMIT_MB, else the
// machine's available memory (MemAvailable in /proc/meminfo).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace vp {

void set_memory_limit_mb(double mb);  // <= 0: back to the default
double memory_limit_bytes();          // +inf when unknown

// Throws InputError(file, position, "... needs about X MB ... limit Y MB ...")
// when `bytes` exceeds the limit.
void admit_memory(double bytes, const std::string& what, const std::string& file, const std::string& position = "");

// This process's resident memory now (VmRSS), 0 when unknown.
double resident_bytes();
// Returns the allocator's free pages to the system (glibc malloc_trim), so
// that memory freed between two stages of a large job leaves the peak.
void release_free_memory();
// Asks for transparent huge pages on [p, p + bytes) before it is first
// written (fewer page faults when a large array is filled; Linux THP in
// "madvise" mode). A hint: ignored where unsupported or below 2 MB.
void advise_huge_pages(const void* p, std::size_t bytes);

}  // namespace vp
