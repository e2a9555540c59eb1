#include "core/io.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <iostream>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/memory.hpp"

namespace vp {

namespace fs = std::filesystem;

namespace {
// Only regular files: a FIFO or a device would block or never end. stat's
// own reason names a symlink loop or a missing permission.
struct stat regular_file_stat(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, "", errno == ENOENT ? std::string("no such file") : std::string(std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", "is a directory, expected a file");
  if (!S_ISREG(st.st_mode)) throw InputError(path, "", "is not a regular file (a FIFO, socket or device)");
  return st;
}
}  // namespace

std::string read_file(const std::string& path) {
  const struct stat st = regular_file_stat(path);
  // Decompressed input beyond the file's own size is admitted like any
  // allocation (a gzip bomb stops at the memory limit, not in the
  // allocator); the text is held twice at most while a reader parses it.
  // Plain files are admitted by their readers, from the counts they declare.
  const double limit = memory_limit_bytes();
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  gzbuffer(f, 1 << 17);
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    int n = gzread(f, buf, sizeof buf);
    if (n < 0) {
      int err = 0;
      std::string msg = gzerror(f, &err);
      gzclose(f);
      throw InputError(path, fmt::format("byte {}", out.size()), "read error: " + msg);
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > static_cast<std::size_t>(st.st_size) && static_cast<double>(out.size()) * 2 > limit) {
      gzclose(f);
      admit_memory(static_cast<double>(out.size()) * 2, "reading the file (decompressed)", path,
                   fmt::format("byte {}", out.size()));
    }
  }
  // A truncated gzip stream reads as a short file with no error from gzread;
  // gzclose reports it.
  int rc = gzclose(f);
  if (rc != Z_OK && rc != Z_BUF_ERROR)
    throw InputError(path, fmt::format("byte {}", out.size()), "corrupt or truncated gzip stream");
  if (rc == Z_BUF_ERROR) throw InputError(path, fmt::format("byte {}", out.size()), "truncated gzip stream");
  return out;
}

std::string shell_word(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

void refuse_control_characters(const std::vector<const std::string*>& values) {
  for (const std::string* s : values)
    if (std::any_of(s->begin(), s->end(), [](unsigned char ch) { return ch < 0x20 || ch == 0x7f; }))
      throw InputError(*s, "", "a value with control characters cannot be written into a job script");
}

namespace {
// The mappings the SIGBUS handler may repair: a fixed table (a handler may
// not allocate or lock), each entry published by its begin pointer.
struct MappedRange {
  std::atomic<const char*> begin{nullptr};
  std::atomic<std::size_t> size{0};
  std::atomic<bool> truncated{false};
};
constexpr int kMappedSlots = 64;
MappedRange g_mapped[kMappedSlots];
struct sigaction g_previous_sigbus {};
std::uintptr_t g_page_mask = 0;

void on_sigbus(int sig, siginfo_t* info, void* context) {
  const auto* at = static_cast<const char*>(info->si_addr);
  for (MappedRange& m : g_mapped) {
    const char* b = m.begin.load();
    if (!b || at < b || at >= b + m.size.load()) continue;
    void* page = reinterpret_cast<void*>(reinterpret_cast<std::uintptr_t>(at) & g_page_mask);
    if (::mmap(page, ~g_page_mask + 1, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0) == MAP_FAILED) break;
    m.truncated.store(true);
    return;  // the read is retried, on the zero page
  }
  // Not a mapping of ours: whatever was there before.
  if (g_previous_sigbus.sa_flags & SA_SIGINFO) {
    if (g_previous_sigbus.sa_sigaction) return g_previous_sigbus.sa_sigaction(sig, info, context);
  } else if (g_previous_sigbus.sa_handler != SIG_DFL && g_previous_sigbus.sa_handler != SIG_IGN) {
    return g_previous_sigbus.sa_handler(sig);
  }
  ::signal(SIGBUS, SIG_DFL);  // the default action, once the handler returns
  ::raise(SIGBUS);
}

// A slot for [begin, begin + size), or -1 when the table is full.
int guard_mapping(const char* begin, std::size_t size) {
  static std::once_flag installed;
  std::call_once(installed, [] {
    g_page_mask = ~(static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE)) - 1);
    struct sigaction sa {};
    sa.sa_sigaction = on_sigbus;
    sa.sa_flags = SA_SIGINFO;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGBUS, &sa, &g_previous_sigbus);
  });
  for (int k = 0; k < kMappedSlots; ++k) {
    MappedRange& m = g_mapped[k];
    std::size_t free = 0;  // a slot is free while its size is 0
    if (!m.size.compare_exchange_strong(free, size)) continue;
    m.truncated.store(false);
    m.begin.store(begin);
    return k;
  }
  return -1;
}
}  // namespace

FileBytes::FileBytes(const std::string& path) : path_(path) {
  const struct stat st = regular_file_stat(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, "", fmt::format("cannot open: {}", std::strerror(errno)));
  unsigned char magic[2] = {0, 0};
  const bool gzip = ::pread(fd, magic, 2, 0) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
  const auto size = static_cast<std::size_t>(st.st_size);
  void* p = gzip || size == 0 ? MAP_FAILED : ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {  // compressed, empty, or not mappable: read it
    owned_ = read_file(path);
    return;
  }
  slot_ = guard_mapping(static_cast<const char*>(p), size);
  if (slot_ < 0) {  // more files mapped at once than the handler keeps: read this one
    ::munmap(p, size);
    owned_ = read_file(path);
    return;
  }
  ::madvise(p, size, MADV_SEQUENTIAL);
  map_ = static_cast<const char*>(p);
  size_ = size;
}

void FileBytes::check_unchanged() const {
  if (slot_ >= 0 && g_mapped[slot_].truncated.load())
    throw InputError(path_, "", "the file was truncated while it was read (another process wrote it?)");
}

FileBytes::~FileBytes() {
  if (!map_) return;
  g_mapped[slot_].begin.store(nullptr);
  ::munmap(const_cast<char*>(map_), size_);
  g_mapped[slot_].size.store(0);
}

void check_output_path(const std::string& path) {
  if (path == "-") return;  // standard output
  fs::path target(path);
  std::error_code ec;
  if (path.empty()) throw InputError(path, "", "empty output path");
  if (fs::is_directory(target, ec)) throw InputError(path, "", "output path is a directory");
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(path, "", "output folder does not exist");
  std::random_device rd;
  const fs::path probe = dir / fmt::format(".{}.probe{:08x}", target.filename().string(), rd());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) throw InputError(path, "", fmt::format("cannot write in {}: {}", dir.string(), std::strerror(errno)));
  ::close(fd);
  ::unlink(probe.c_str());
}

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer) {
  if (path == "-") {
    writer(std::cout);
    std::cout.flush();
    if (!std::cout) throw InputError("-", "", "could not write to standard output");
    return;
  }
  fs::path target(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw InputError(path, "", "output path is a directory");
  fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw InputError(path, "", "output folder does not exist");
  std::random_device rd;
  fs::path tmp = dir / fmt::format(".{}.tmp{:08x}", target.filename().string(), rd());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path, "", fmt::format("cannot write: {}", std::strerror(errno)));
      writer(out);
      out.flush();
      if (!out) throw InputError(path, "", "write failed (disk full?)");
    }
    // fsync so that a crash after the rename cannot expose an empty file.
    if (FILE* f = std::fopen(tmp.c_str(), "rb")) {
      ::fsync(fileno(f));
      std::fclose(f);
    }
    fs::rename(tmp, target, ec);
    if (ec) throw InputError(path, "", "cannot rename into place: " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void Fnv1a::bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= p[i];
    h_ *= kPrime;
  }
}

void Fnv1a::f64(double v) {
  if (v == 0.0) v = 0.0;  // +0 and -0 hash alike
  u64(std::bit_cast<std::uint64_t>(v));
}

std::string Fnv1a::hex() const { return fmt::format("{:016x}", h_); }

std::string hash_hex(std::string_view data) {
  Fnv1a h;
  h.bytes(data.data(), data.size());
  return h.hex();
}

}  // namespace vp
