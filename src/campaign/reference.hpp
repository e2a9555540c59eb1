// Reference values of an instance suite (bench/suite/REFERENCE.tsv): per
// instance and coverage target, the best cover known and the best certified
// lower bound, with what found and what proved them (docs/formats.md,
// "Reference values"). Derived from campaign records, read by `vpbench report
// --reference` and checked by `vpbench suite build`.
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace vp {

struct ReferenceRow {
  std::string instance, fingerprint;
  double rcc = 1.0;
  std::optional<double> best_known;
  std::string found_by;
  std::optional<double> lower_bound;
  std::string bound_by;
  bool proven = false;  // best_known <= lower_bound: the optimum
  double seconds = 0;   // wall time of the run that gave the bound
};

struct Reference {
  std::vector<std::string> comments;  // '#' lines: provenance (commit, machine, command)
  std::vector<ReferenceRow> rows;
  const ReferenceRow* find(const std::string& instance, double rcc) const;
};

Reference read_reference(const std::string& path);  // InputError naming file, line and column
void write_reference(const Reference& ref, const std::string& path);

// The reference of a result set: per (instance, rcc), the least verified
// objective and the greatest verified lower bound over every run.
Reference reference_from_records(const std::vector<nlohmann::json>& records);

// An earlier reference brought up to date with a newer one: per row the
// smaller cover and the greater bound, rows of either kept, the base's
// comments kept (the raw runs behind a committed reference are not kept, so
// references accumulate). A row whose fingerprint differs between the two is
// an InputError naming it.
Reference merge_reference(const Reference& base, const Reference& fresh);

}  // namespace vp
