// Instance files: the native text format (docs/formats.md, "vpbench-instance 1")
// and OR-Library scp / rail (plain or gzip). Every reader reports errors with
// file, line and reason; every writer is atomic.
#pragma once
#include <string>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

enum class InstanceFormat { Auto, Vpi, OrlibScp, OrlibRail };

// Parses "auto", "vpi", "orlib"/"scp", "rail"; InputError otherwise.
InstanceFormat parse_instance_format(const std::string& s);

// Auto: native when the file starts with "vpbench-instance", rail when the file
// name starts with "rail", scp otherwise.
Instance read_instance(const std::string& path, InstanceFormat format = InstanceFormat::Auto);
Instance parse_vpi(const std::string& text, const std::string& source);
Instance parse_orlib_scp(const std::string& text, const std::string& source);
Instance parse_orlib_rail(const std::string& text, const std::string& source);

void write_vpi(const Instance& inst, const std::string& path);
std::string vpi_text(const Instance& inst);
// OR-Library scp keeps only the set system and costs (costs must be integers);
// the returned warnings say what was dropped (face weights, geometry).
std::vector<std::string> write_orlib_scp(const Instance& inst, const std::string& path);

}  // namespace vp
