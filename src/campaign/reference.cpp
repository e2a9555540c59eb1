#include "campaign/reference.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "campaign/records.hpp"

namespace vp {

namespace {
const char* const kColumns[] = {"instance",    "fingerprint", "rcc",    "best_known", "found_by",
                                "lower_bound", "bound_by",    "proven", "seconds"};
constexpr std::size_t kCount = std::size(kColumns);

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> f;
  std::string x;
  std::stringstream ss(line);
  while (std::getline(ss, x, '\t')) f.push_back(x);
  if (!line.empty() && line.back() == '\t') f.emplace_back();
  return f;
}

double tsv_number(const std::string& s, const std::string& path, std::size_t line, const char* column) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    throw InputError(path, fmt::format("line {}, column {}", line, column),
                     fmt::format("'{}' is not a finite number", s));
  return v;
}

std::string num_text(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : "-"; }
}  // namespace

const ReferenceRow* Reference::find(const std::string& instance, double rcc) const {
  for (const auto& r : rows)
    if (r.instance == instance && std::abs(r.rcc - rcc) < 1e-12) return &r;
  return nullptr;
}

Reference read_reference(const std::string& path) {
  const std::string text = read_file(path);
  std::istringstream in(text);
  Reference ref;
  std::string line;
  std::size_t lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (line[0] == '#') {
      ref.comments.push_back(line.substr(1));
      continue;
    }
    const auto f = split_tabs(line);
    if (!header) {
      for (std::size_t k = 0; k < kCount; ++k)
        if (f.size() != kCount || f[k] != kColumns[k])
          throw InputError(path, fmt::format("line {}", lineno),
                           "expected the header instance, fingerprint, rcc, best_known, found_by, lower_bound, "
                           "bound_by, proven, seconds (tab-separated)");
      header = true;
      continue;
    }
    if (f.size() != kCount)
      throw InputError(path, fmt::format("line {}", lineno), fmt::format("{} fields, expected {}", f.size(), kCount));
    ReferenceRow r;
    r.instance = f[0];
    r.fingerprint = f[1];
    r.rcc = tsv_number(f[2], path, lineno, "rcc");
    if (!(r.rcc > 0 && r.rcc <= 1))
      throw InputError(path, fmt::format("line {}, column rcc", lineno), "outside (0, 1]");
    if (f[3] != "-") r.best_known = tsv_number(f[3], path, lineno, "best_known");
    r.found_by = f[4];
    if (f[5] != "-") r.lower_bound = tsv_number(f[5], path, lineno, "lower_bound");
    r.bound_by = f[6];
    if (f[7] != "yes" && f[7] != "no")
      throw InputError(path, fmt::format("line {}, column proven", lineno), "expected yes or no");
    r.proven = f[7] == "yes";
    r.seconds = tsv_number(f[8], path, lineno, "seconds");
    if (r.proven && !(r.best_known && r.lower_bound && *r.best_known <= *r.lower_bound + 1e-9))
      throw InputError(path, fmt::format("line {}", lineno), "proven says yes, but best_known exceeds lower_bound");
    if (r.best_known && r.lower_bound && *r.lower_bound > *r.best_known + 1e-9)
      throw InputError(path, fmt::format("line {}", lineno), "lower_bound exceeds best_known");
    ref.rows.push_back(std::move(r));
  }
  if (!header) throw InputError(path, "", "no header line");
  return ref;
}

void write_reference(const Reference& ref, const std::string& path) {
  write_file_atomic(path, [&](std::ostream& out) {
    for (const auto& c : ref.comments) out << '#' << c << '\n';
    for (std::size_t k = 0; k < kCount; ++k) out << kColumns[k] << (k + 1 < kCount ? '\t' : '\n');
    for (const auto& r : ref.rows)
      out << fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{:.1f}\n", r.instance, r.fingerprint, r.rcc,
                         num_text(r.best_known), r.found_by.empty() ? "-" : r.found_by, num_text(r.lower_bound),
                         r.bound_by.empty() ? "-" : r.bound_by, r.proven ? "yes" : "no", r.seconds);
  });
}

namespace {
// Takes the candidate's cover where it is smaller and its bound where it is
// greater (of equal bounds, the one proved faster).
void take_better(ReferenceRow& r, const ReferenceRow& c) {
  if (c.best_known && (!r.best_known || *c.best_known < *r.best_known)) {
    r.best_known = c.best_known;
    r.found_by = c.found_by;
  }
  if (c.lower_bound && (!r.lower_bound || *c.lower_bound > *r.lower_bound ||
                        (*c.lower_bound == *r.lower_bound && c.seconds < r.seconds))) {
    r.lower_bound = c.lower_bound;
    r.bound_by = c.bound_by;
    r.seconds = c.seconds;
  }
}

Reference from_rows(std::map<std::pair<std::string, double>, ReferenceRow>& rows) {
  Reference ref;
  for (auto& [key, r] : rows) {
    r.proven = r.best_known && r.lower_bound && *r.best_known <= *r.lower_bound + 1e-9;
    ref.rows.push_back(std::move(r));
  }
  return ref;
}
}  // namespace

Reference reference_from_records(const std::vector<nlohmann::json>& records) {
  std::map<std::pair<std::string, double>, ReferenceRow> rows;
  for (const auto& rec : records) {
    if (!answered(rec.value("status", "")) || !rec["instance_fingerprint"].is_string()) continue;
    ReferenceRow c;
    c.instance = rec["instance"].get<std::string>();
    c.rcc = rec["rcc"].get<double>();
    c.fingerprint = rec["instance_fingerprint"].get<std::string>();
    const std::string label = rec["label"].get<std::string>();
    if (rec["objective"].is_number()) {
      c.best_known = rec["objective"].get<double>();
      c.found_by = label;
    }
    if (rec["lower_bound"].is_number()) {
      c.lower_bound = rec["lower_bound"].get<double>();
      const std::string proof = rec.value("bound_proof", "");
      c.bound_by = label + ": " + (proof.empty() ? std::string("LP dual certificate") : proof);
      c.seconds = rec["wall_s"].is_number() ? rec["wall_s"].get<double>() : 0.0;
    }
    ReferenceRow& r = rows[{c.instance, c.rcc}];
    if (r.instance.empty()) {
      r.instance = c.instance;
      r.rcc = c.rcc;
      r.fingerprint = c.fingerprint;
    }
    take_better(r, c);
  }
  return from_rows(rows);
}

Reference merge_reference(const Reference& base, const Reference& fresh) {
  std::map<std::pair<std::string, double>, ReferenceRow> rows;
  for (const ReferenceRow& r : base.rows) rows[{r.instance, r.rcc}] = r;
  for (const ReferenceRow& c : fresh.rows) {
    auto [it, added] = rows.try_emplace({c.instance, c.rcc}, c);
    if (added) continue;
    if (it->second.fingerprint != c.fingerprint)
      throw InputError("", "",
                       fmt::format("{} at rcc {}: fingerprint {} in the base reference, {} in the records (a different "
                                   "instance under the same name)",
                                   c.instance, c.rcc, it->second.fingerprint, c.fingerprint));
    take_better(it->second, c);
  }
  Reference ref = from_rows(rows);
  ref.comments = base.comments;
  return ref;
}

}  // namespace vp
