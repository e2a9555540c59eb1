// File input/output shared by every format: whole-file reads (transparently
// gunzipped), atomic writes, and the content hash used for fingerprints.
#pragma once
#include <array>
#include <bit>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace vp {

// Reads a whole file; gzip-compressed files are decompressed (zlib detects the
// magic, plain files pass through). Throws InputError naming the file.
std::string read_file(const std::string& path);

// A whole file's bytes for a reader: a plain file is memory-mapped (no copy;
// the pages come from the page cache as the reader reaches them), a
// gzip-compressed one is read and inflated by read_file. The same checks and
// errors as read_file.
//
// A mapped file that another process truncates while it is read would end
// the reader with SIGBUS at the first page past the new end. Instead the
// pages past the end read as zeros (a SIGBUS handler maps zero pages over
// them, for this mapping only; any other SIGBUS keeps its own action), and
// check_unchanged() reports it: readers call it after parsing, and before
// reporting a parse error, which the zeros may have caused.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const { return map_ ? std::string_view(map_, size_) : std::string_view(owned_); }
  // InputError naming the file when it was truncated while mapped.
  void check_unchanged() const;

 private:
  std::string path_;
  std::string owned_;
  const char* map_ = nullptr;
  std::size_t size_ = 0;
  int slot_ = -1;  // its entry in the SIGBUS handler's table of mappings
};

// Writes a file atomically: the content goes to a temporary file in the same
// folder, which is renamed over `path` only after `writer` returned and the data
// were flushed. A failure or interruption leaves no partial `path` behind.
// The path "-" is standard output.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& writer);

// Checks before any work that `path` can be written: its folder exists and
// accepts a new file (a probe file is created and removed there), and it is
// not a folder. InputError naming the path otherwise: a typo in -o costs
// nothing rather than the run.
void check_output_path(const std::string& path);

// s as one POSIX shell word (single-quoted), for job lines and scripts.
std::string shell_word(const std::string& s);
// InputError naming the value when one holds a control character: a line
// break would end a comment or an #SBATCH line even inside quotes.
void refuse_control_characters(const std::vector<const std::string*>& values);

// 64-bit FNV-1a; stable across platforms and versions (docs/formats.md).
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n);
  // The eight little-endian bytes of v. A zero byte only multiplies by the
  // prime, so the z zero high bytes of v are one multiplication by prime^z:
  // the same digest, in fewer dependent steps (face ids below 2^24 take
  // three steps and one multiplication, not eight steps).
  void u64(std::uint64_t v) {
    const int significant = (std::bit_width(v) + 7) / 8;
    for (int i = 0; i < significant; ++i) {
      h_ ^= (v >> (8 * i)) & 0xff;
      h_ *= kPrime;
    }
    h_ *= kPrimePowers[8 - significant];
  }
  void f64(double v);
  void str(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  std::uint64_t digest() const { return h_; }
  std::string hex() const;

 private:
  static constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  static constexpr std::array<std::uint64_t, 9> kPrimePowers = [] {  // prime^z mod 2^64
    std::array<std::uint64_t, 9> p{1};
    for (std::size_t z = 1; z < p.size(); ++z) p[z] = p[z - 1] * kPrime;
    return p;
  }();
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::string hash_hex(std::string_view data);

}  // namespace vp
