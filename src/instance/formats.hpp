// Instance files: the native text format (docs/formats.md, "vpbench-instance 1"),
// its binary twin (.vpb, "vpbench binary instance") and OR-Library scp / rail
// (each plain or gzip). Every reader reports errors with
// file, line and reason; every writer is atomic.
#pragma once
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

enum class InstanceFormat { Auto, Vpi, Vpb, OrlibScp, OrlibRail };

// Parses "auto", "vpi", "vpb", "orlib"/"scp", "rail"; InputError otherwise.
InstanceFormat parse_instance_format(const std::string& s);

// The first 8 bytes of a binary instance (after gunzip).
inline constexpr std::string_view kBinaryMagic{"\x89VPB\r\n\x1a\n", 8};

// Auto: native when the file starts with "vpbench-instance", binary when it
// starts with kBinaryMagic, rail when the file name starts with "rail", scp
// otherwise.
Instance read_instance(const std::string& path, InstanceFormat format = InstanceFormat::Auto);
Instance parse_vpi(std::string_view text, const std::string& source);
Instance parse_orlib_scp(std::string_view text, const std::string& source);
Instance parse_orlib_rail(std::string_view text, const std::string& source);

// Refuses (InputError, core/memory.hpp) an instance of these counts whose
// loaded size would exceed the memory limit; both readers call it before
// allocating.
void admit_instance_memory(double views, double faces, double nnz, double edges, double vertices,
                           const std::string& file, const std::string& position);

// The text format, streamed (write_vpi holds no copy of the file in memory).
void write_vpi(const Instance& inst, const std::string& path);
void write_vpi_to(const Instance& inst, std::ostream& out);
std::string vpi_text(const Instance& inst);
// The binary format: the same content bit for bit (the same fingerprint),
// gzip-compressed when `path` ends in .gz.
void write_vpb(const Instance& inst, const std::string& path);
// The binary file's size per nonzero on extracted instances, which write_vpb
// holds in memory while writing (measured: docs/performance.md, "Extraction
// memory"); used by extraction's memory estimate.
inline constexpr double kVpbBytesPerNonzero = 1.2;
std::string vpb_bytes(const Instance& inst);
Instance parse_vpb(std::string_view bytes, const std::string& source);
// OR-Library scp keeps only the set system and costs (costs must be integers);
// the returned warnings say what was dropped (face weights, geometry).
std::vector<std::string> write_orlib_scp(const Instance& inst, const std::string& path);

}  // namespace vp
