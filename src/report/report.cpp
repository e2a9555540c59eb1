#include "report/report.hpp"

#include "campaign/reference.hpp"
#include "report/report_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "campaign/records.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/process.hpp"
#include "core/text_reader.hpp"
#include "solution/solution.hpp"

namespace vp {

namespace fs = std::filesystem;
using nlohmann::json;

namespace report {

const Cell* Table::cell(const std::string& instance, const std::string& label, double rcc) const {
  auto it = cells.find({instance, label, rcc});
  return it == cells.end() ? nullptr : &it->second;
}

const Ref* Table::ref(const std::string& instance, double rcc) const {
  auto it = refs.find({instance, rcc});
  return it == refs.end() ? nullptr : &it->second;
}

void Output::emit(const std::string& name, const std::string& content) {
  const std::string p = (dir / name).string();
  write_file_atomic(p, [&](std::ostream& o) { o << content; });
  sum.files.push_back(p);
}

fs::path results_dir_of(const std::string& results) {
  return fs::is_directory(results) ? fs::path(results) : fs::path(results).parent_path();
}

std::optional<Solution> solution_of_record(const json& record, const fs::path& results_dir) {
  if (!record.contains("solution") || !record["solution"].is_string()) return std::nullopt;
  const fs::path p = results_dir / record["solution"].get<std::string>();
  if (!fs::is_regular_file(p)) return std::nullopt;
  try {
    return read_solution(p.string());
  } catch (const InputError&) {
    return std::nullopt;
  }
}

std::string num(double x) {
  if (std::fabs(x - std::round(x)) < 1e-9) return fmt::format("{:.0f}", x);
  return fmt::format("{:.2f}", x);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

bool is_training_best(const std::string& label) {
  const std::string suffix = kTrainingBest;
  return label.size() > suffix.size() && label.compare(label.size() - suffix.size(), suffix.size(), suffix) == 0;
}

const std::vector<const char*>& record_scalars() {
  static const std::vector<const char*> keys = {"run_id",          "campaign",    "instance",   "instance_fingerprint",
                                                "label",           "solver",      "rcc",        "seed",
                                                "status",          "objective",   "views",      "lower_bound",
                                                "certified_bound", "bound_proof", "coverage",   "time_s",
                                                "time_to_best_s",  "wall_s",      "time_limit", "memory_peak_mb",
                                                "improve",         "message",     "host",       "machine",
                                                "commit",          "started"};
  return keys;
}

std::string params_text(const json& record) {
  std::string params;
  const json given = record.value("params", json::object());  // iterated below: not a temporary
  for (const auto& [k, v] : given.items())
    params += (params.empty() ? "" : ";") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  return params;
}

double stdev(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

double best_of(const Cell& c) {
  return c.objective.empty() ? NAN : *std::min_element(c.objective.begin(), c.objective.end());
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string rcc_text(double r) { return fmt::format("{}", r); }

std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("''") : std::string(1, ch);
  return q + "'";
}

namespace {

// The RL agents' verified best-during-training answers get a row of their own.
void add_training_best(Table& t, const json& r, const std::string& inst, const std::string& label, double rcc) {
  if (!r.contains("best_during_training") || !r["best_during_training"].is_object() ||
      !r["best_during_training"].value("verified", false))
    return;
  const std::string bl = label + kTrainingBest;
  t.labels.add(bl);
  t.solver_of[bl] = r.value("solver", label);
  Cell& b = t.cells[{inst, bl, rcc}];
  const json& best = r["best_during_training"];
  b.objective.push_back(best["objective"].get<double>());
  b.time_s.push_back(r["time_s"].is_number() ? r["time_s"].get<double>() : 0.0);
  // Records before the alternative carried its time give the run's.
  b.time_to_best.push_back(best.value("time_s", b.time_s.back()));
}

void add_reference(Table& t, const json& r) {
  if (!answered(r.value("status", ""))) return;
  Ref& f = t.refs[{r["instance"].get<std::string>(), r["rcc"].get<double>()}];
  if (r["objective"].is_number()) f.best = std::min(f.best, r["objective"].get<double>());
  // A verified training best is an answer too: nothing is better than the best found.
  if (r.contains("best_during_training") && r["best_during_training"].is_object() &&
      r["best_during_training"].value("verified", false) && r["best_during_training"]["objective"].is_number())
    f.best = std::min(f.best, r["best_during_training"]["objective"].get<double>());
  if (r["lower_bound"].is_number()) f.bound = std::max(f.bound, r["lower_bound"].get<double>());
  if (r["status"] == "OPTIMAL") f.optimal = true;
}

}  // namespace

Table collect(std::vector<json> records) {
  Table t;
  t.records = std::move(records);
  for (const auto& r : t.records) {
    const std::string inst = r.value("instance", "?"), label = r.value("label", "?"), st = r.value("status", "?");
    const double rcc = r.value("rcc", 1.0);
    t.instances.add(inst);
    t.labels.add(label);
    t.rccs.insert(rcc);
    t.solver_of[label] = r.value("solver", label);
    add_training_best(t, r, inst, label, rcc);
    Cell& c = t.cells[{inst, label, rcc}];
    c.records.push_back(r);
    if (answered(st) && r["objective"].is_number()) {
      c.objective.push_back(r["objective"].get<double>());
      c.time_s.push_back(r["time_s"].is_number() ? r["time_s"].get<double>() : r.value("wall_s", 0.0));
      c.time_to_best.push_back(r["time_to_best_s"].is_number() ? r["time_to_best_s"].get<double>() : NAN);
    } else {
      c.failures.push_back(st);
    }
    add_reference(t, r);
  }
  for (auto& [k, f] : t.refs)
    if (f.optimal) f.bound = f.best;
  return t;
}

}  // namespace report

namespace {

using namespace report;

// TSV of best-known values: a header naming "instance" and "best_known".
std::map<std::string, double> read_optima(const std::string& path) {
  std::string text = read_file(path);
  std::istringstream in(text);
  std::string line;
  int ci = -1, cb = -1;
  std::size_t lineno = 0;
  std::map<std::string, double> out;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, '\t')) f.push_back(x);
    if (ci < 0) {
      for (std::size_t k = 0; k < f.size(); ++k) {
        if (f[k] == "instance") ci = static_cast<int>(k);
        if (f[k] == "best_known" || f[k] == "optimum") cb = static_cast<int>(k);
      }
      if (ci < 0 || cb < 0)
        throw InputError(path, fmt::format("line {}", lineno),
                         "the header needs columns \"instance\" and \"best_known\"");
      continue;
    }
    if (static_cast<int>(f.size()) <= std::max(ci, cb))
      throw InputError(path, fmt::format("line {}", lineno), "fewer columns than the header");
    char* end = nullptr;
    double v = std::strtod(f[cb].c_str(), &end);
    if (end == f[cb].c_str() || !std::isfinite(v))
      throw InputError(path, fmt::format("line {}", lineno), "best_known \"" + f[cb] + "\" is not a number");
    out[f[ci]] = v;
  }
  return out;
}

// "Gap to the reference values": per suite instance and rcc, each solver's best
// cover against the reference's certified lower bound (the optimum where it
// is proven). A record whose instance fingerprint differs from the
// reference's gets no gap, and a warning naming the instance.
std::string reference_section(const std::vector<json>& recs, const std::string& path,
                              std::vector<std::string>& warnings) {
  const Reference ref = read_reference(path);
  std::map<std::pair<std::string, double>, std::map<std::string, double>> best;  // (instance, rcc) -> label -> best
  std::set<std::string> labels, warned;
  for (const auto& r : recs) {
    if (!answered(r.value("status", "")) || !r["objective"].is_number()) continue;
    const std::string inst = r["instance"].get<std::string>();
    const double rcc = r["rcc"].get<double>();
    const ReferenceRow* row = ref.find(inst, rcc);
    if (!row) continue;
    const std::string fp = r["instance_fingerprint"].is_string() ? r["instance_fingerprint"].get<std::string>() : "";
    if (fp != row->fingerprint) {
      if (warned.insert(inst).second)
        warnings.push_back(fmt::format("instance {}: fingerprint {} in the results, {} in {}: no gap computed", inst,
                                       fp, row->fingerprint, path));
      continue;
    }
    const std::string label = r["label"].get<std::string>();
    labels.insert(label);
    auto [it, fresh] = best[{inst, rcc}].try_emplace(label, r["objective"].get<double>());
    if (!fresh) it->second = std::min(it->second, r["objective"].get<double>());
  }
  if (best.empty())
    return fmt::format(
        "## Gap to the reference values (from {})\n\nNo instance of these results (by name and rcc) is in the "
        "reference.\n\n",
        path);
  std::string md = fmt::format(
      "## Gap to the reference values (from {}), in %\n\n"
      "Gap = (best cover - lower bound) / lower bound; **bold** bounds are proven optima.\n\n"
      "| instance | rcc | best known | lower bound |",
      path);
  for (const auto& l : labels) md += " " + l + " |";
  md += "\n|---|---:|---:|---:|";
  for (std::size_t k = 0; k < labels.size(); ++k) md += "---:|";
  md += "\n";
  for (const auto& [key, per_label] : best) {
    const ReferenceRow* row = ref.find(key.first, key.second);
    auto value = [](const std::optional<double>& v) { return v ? num(*v) : std::string("-"); };
    md += fmt::format("| {} | {} | {} | {} |", key.first, rcc_text(key.second), value(row->best_known),
                      row->proven ? "**" + value(row->lower_bound) + "**" : value(row->lower_bound));
    for (const auto& l : labels) {
      auto it = per_label.find(l);
      if (it == per_label.end() || !row->lower_bound || *row->lower_bound <= 0) {
        md += " - |";
        continue;
      }
      md +=
          fmt::format(" {} ({:.1f}) |", num(it->second), 100.0 * (it->second - *row->lower_bound) / *row->lower_bound);
    }
    md += "\n";
  }
  return md + "\n";
}

// A Markdown table, rows solvers, columns instances; rows without any cell are left out.
using CellText = std::function<std::optional<std::string>(const std::string& instance, const std::string& label)>;
// The instances with a run at rcc, in the campaign's order: a table's columns.
std::vector<std::string> instances_at(const Table& t, double rcc) {
  std::vector<std::string> out;
  for (const auto& i : t.instances.items)
    if (std::any_of(t.labels.items.begin(), t.labels.items.end(),
                    [&](const std::string& l) { return t.cell(i, l, rcc) != nullptr; }))
      out.push_back(i);
  return out;
}

std::string solver_table(const Table& t, double rcc, const std::string& title, const CellText& cell) {
  const std::vector<std::string> columns = instances_at(t, rcc);
  std::string s = title + "\n\n| solver |";
  for (const auto& i : columns) s += " " + i + " |";
  s += "\n|---|";
  for (std::size_t k = 0; k < columns.size(); ++k) s += "---:|";
  s += "\n";
  for (const auto& l : t.labels.items) {
    std::string row = "| " + l + " |";
    bool any = false;
    for (const auto& i : columns) {
      auto c = cell(i, l);
      any = any || c.has_value();
      row += c ? " " + *c + " |" : " |";
    }
    if (any) s += row + "\n";
  }
  return s + "\n";
}

// Kaba Table 1's cell: best / mean ± sd of the views over seeds, and the
// failed runs.
std::string views_cell(const Cell& c) {
  std::string cell;
  if (!c.objective.empty())
    cell = c.objective.size() > 1
               ? fmt::format("{} / {:.2f} ± {:.2f}", num(best_of(c)), mean(c.objective), stdev(c.objective))
               : num(best_of(c));
  if (!c.failures.empty()) cell += fmt::format("{}({}×{})", cell.empty() ? "" : " ", c.failures.size(), c.failures[0]);
  return cell;
}

std::string table1_csv_row(const Table& t, double rcc, const std::string& i, const std::string& l, const Cell& c) {
  const double best = best_of(c);
  const double sd = stdev(c.objective);
  return fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{}\n", rcc, csv_field(i), csv_field(l), t.solver_of.at(l),
      std::max(c.records.size(), c.objective.size()), c.objective.size(), std::isnan(best) ? "" : num(best),
      c.objective.empty() ? "" : fmt::format("{:.4f}", mean(c.objective)),
      std::isnan(sd) ? "" : fmt::format("{:.4f}", sd), c.time_s.empty() ? "" : fmt::format("{:.4f}", mean(c.time_s)),
      c.time_to_best.empty() ? "" : fmt::format("{:.4f}", mean(c.time_to_best)), c.failures.size());
}

std::string optimum_row(const Table& t, double rcc) {
  std::string md = "| **optimum or best bound** |";
  for (const auto& i : instances_at(t, rcc)) {
    const Ref* rf = t.ref(i, rcc);
    if (!rf)
      md += " |";
    else if (rf->optimal)
      md += fmt::format(" **{}** (proved) |", num(rf->best));
    else if (std::isfinite(rf->bound))
      md += fmt::format(" ≥ {} |", num(rf->bound));
    else
      md += " no bound |";
  }
  return md + "\n\n";
}

std::string gap_table(const Table& t, double rcc) {
  const bool have_ref = std::any_of(t.instances.items.begin(), t.instances.items.end(), [&](const std::string& i) {
    const Ref* rf = t.ref(i, rcc);
    return rf && std::isfinite(rf->bound) && rf->bound > 0;
  });
  if (!have_ref)
    return "No optimum or lower bound is known at this rcc (campaigns with ilp-cbc, lp-ipopt or lagrangian give one), "
           "so no gap table.\n\n";
  return solver_table(
      t, rcc, fmt::format("### Gap to the optimum (or, *italic*, to the best bound) at rcc = {}, in %", rcc_text(rcc)),
      [&](const std::string& i, const std::string& l) -> std::optional<std::string> {
        const Cell* c = t.cell(i, l, rcc);
        const Ref* rf = t.ref(i, rcc);
        if (!c || c->objective.empty() || !rf || !std::isfinite(rf->bound) || rf->bound <= 0) return std::nullopt;
        const double gap = 100.0 * (best_of(*c) - rf->bound) / rf->bound;
        return rf->optimal ? fmt::format("{:.1f}", gap) : fmt::format("*{:.1f}*", gap);
      });
}

// One rcc: views used (Kaba Table 1 layout), the optimum row, gaps, times.
// Appends the cells' rows to table1.csv.
std::string views_section(const Table& t, double rcc, std::string& csv) {
  const std::vector<std::string> columns = instances_at(t, rcc);
  std::string md = fmt::format("## Views used at rcc = {} (Kaba Table 1 layout)\n\n| solver |", rcc_text(rcc));
  for (const auto& i : columns) md += " " + i + " |";
  md += "\n|---|";
  for (std::size_t k = 0; k < columns.size(); ++k) md += "---:|";
  md += "\n";
  for (const auto& l : t.labels.items) {
    bool any = false;
    std::string row = "| " + l + " |";
    for (const auto& i : columns) {
      const Cell* c = t.cell(i, l, rcc);
      if (!c) {
        row += " |";
        continue;
      }
      any = true;
      row += fmt::format(" {} |", views_cell(*c));
      csv += table1_csv_row(t, rcc, i, l, *c);
    }
    if (any) md += row + "\n";
  }
  md += optimum_row(t, rcc) + gap_table(t, rcc);
  md += solver_table(t, rcc,
                     fmt::format("### Time at rcc = {}: mean seconds to the best answer / in total", rcc_text(rcc)),
                     [&](const std::string& i, const std::string& l) -> std::optional<std::string> {
                       const Cell* c = t.cell(i, l, rcc);
                       if (!c || c->time_s.empty()) return std::nullopt;
                       return fmt::format("{:.3f} / {:.3f}", mean(c->time_to_best), mean(c->time_s));
                     });
  return md + "\n";
}

// The tour stage (when the campaign had one): flight length and coverage per metre.
std::string tours_section(const std::vector<json>& recs) {
  if (std::none_of(recs.begin(), recs.end(), [](const json& r) { return r.contains("tour") && r["tour"].is_object(); }))
    return "";
  std::string md =
      "## Tours: total length / longest robot tour, distance to 90 % coverage, coverage within the travel budget\n\n"
      "| instance | rcc | solver | views | total length | max length | to 90 % | final coverage | within budget |\n"
      "|---|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : recs) {
    if (!r.contains("tour") || !r["tour"].is_object()) continue;
    const json& t = r["tour"];
    auto f = [&](const char* k) {
      return t.contains(k) && t[k].is_number() ? fmt::format("{:.2f}", t[k].get<double>()) : std::string("-");
    };
    if (t.value("status", "") != "OK") {
      md += fmt::format("| {} | {} | {} | tour {} | | | | | |\n", r["instance"].get<std::string>(), rcc_text(r["rcc"]),
                        r["label"].get<std::string>(), t.value("status", "?"));
      continue;
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r["instance"].get<std::string>(),
                      rcc_text(r["rcc"]), r["label"].get<std::string>(),
                      r["views"].is_null() ? "-" : std::to_string(r["views"].get<int>()), f("total_length"),
                      f("max_length"), f("distance_to_90"), f("final_coverage"), f("coverage_within_budget"));
  }
  return md + "\n";
}

// OR-Library: gaps to the best-known values; also written as orlib-gaps.csv.
std::string orlib_section(const Table& t, const std::string& optima_path, Output& out) {
  const auto optima = read_optima(optima_path);
  std::string md =
      fmt::format("## Gap to the best-known value (from {}), in %\n\n| instance | best known |", optima_path);
  for (const auto& l : t.labels.items) md += " " + l + " |";
  md += "\n|---|---:|";
  for (std::size_t k = 0; k < t.labels.items.size(); ++k) md += "---:|";
  md += "\n";
  std::string csv = "instance,rcc,best_known,label,best,gap_percent\n";
  std::map<std::string, std::vector<double>> gaps;
  for (const auto& i : t.instances.items) {
    auto o = optima.find(i);
    if (o == optima.end()) continue;
    md += fmt::format("| {} | {} |", i, num(o->second));
    for (const auto& l : t.labels.items) {
      const Cell* c = t.cell(i, l, 1.0);
      if (!c || c->objective.empty()) {
        md += " - |";
        continue;
      }
      const double best = best_of(*c), gap = 100.0 * (best - o->second) / o->second;
      gaps[l].push_back(gap);
      md += fmt::format(" {} ({:.2f}) |", num(best), gap);
      csv += fmt::format("{},1,{},{},{},{:.4f}\n", csv_field(i), o->second, csv_field(l), num(best), gap);
    }
    md += "\n";
  }
  md += "| **mean gap** | |";
  for (const auto& l : t.labels.items) md += gaps[l].empty() ? " - |" : fmt::format(" {:.2f} |", mean(gaps[l]));
  out.emit("orlib-gaps.csv", csv);
  return md + "\n\n";
}

// Failures, listed so none goes unnoticed.
std::string failures_section(const std::vector<json>& recs) {
  std::string fails;
  for (const auto& r : recs)
    if (!answered(r.value("status", "")))
      fails +=
          fmt::format("| {} | {} | {} | {} | {} | {} |\n", r.value("instance", ""), r.value("label", ""),
                      rcc_text(r.value("rcc", 1.0)), r.value("seed", 0), r.value("status", ""), r.value("message", ""));
  return fails.empty() ? "No failed run.\n"
                       : "## Runs without a valid answer\n\n| instance | solver | rcc | seed | status | message |\n"
                         "|---|---|---:|---:|---|---|\n" +
                             fails;
}

// One row per record with every scalar it carries: parameters as k=v;k=v,
// the RL agents' best answer during training in its own columns.
std::string runs_csv(const std::vector<json>& recs) {
  const std::vector<const char*>& kScalars = record_scalars();
  auto cell = [](const json& r, const char* k) -> std::string {
    if (!r.contains(k) || r[k].is_null()) return "";
    return r[k].is_string() ? csv_field(r[k].get<std::string>()) : r[k].dump();
  };
  std::string csv;
  for (const char* k : kScalars) csv += std::string(k) + ",";
  csv += "params,training_best_objective,training_best_views,training_best_time_s\n";
  for (const auto& r : recs) {
    for (const char* k : kScalars) csv += cell(r, k) + ",";
    const std::string params = params_text(r);
    const json best = r.value("best_during_training", json::object());
    csv += fmt::format("{},{},{},{}\n", csv_field(params), cell(best, "objective"), cell(best, "views"),
                       cell(best, "time_s"));
  }
  return csv;
}

// The distinct values of a record field, with how many records hold each.
std::string distinct(const std::vector<json>& recs, const char* key) {
  std::map<std::string, int> n;
  for (const auto& r : recs)
    if (r.contains(key) && !r[key].is_null())
      ++n[r[key].is_string()   ? r[key].get<std::string>()
          : r[key].is_number() ? num(r[key].get<double>())
                               : r[key].dump()];
  std::string s;
  for (const auto& [v, c] : n) s += fmt::format("{}{} ({})", s.empty() ? "" : ", ", v.empty() ? "unknown" : v, c);
  return s.empty() ? "unknown" : s;
}

// What the results are of: campaign, commits, machines, limits and seeds.
std::string header_section(const Table& t, const std::string& results) {
  std::string md = fmt::format("# vpbench report: campaign '{}'\n\n{} records from `{}`.\n\n",
                               t.records.front().value("campaign", "?"), t.records.size(), results);
  md += "| | values (records) |\n|---|---|\n";
  md += "| commit | " + distinct(t.records, "commit") + " |\n";
  md += "| host | " + distinct(t.records, "host") + " |\n";
  md += "| machine | " + distinct(t.records, "machine") + " |\n";
  md += "| time limit, s | " + distinct(t.records, "time_limit") + " |\n";
  md += "| seed | " + distinct(t.records, "seed") + " |\n\n";
  return md;
}

// P(X >= k) for X ~ Binomial(n, 1/2).
double binomial_tail(int k, int n) {
  double p = 0;
  for (int x = std::max(k, 0); x <= n; ++x)
    p += std::exp(std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) - n * std::log(2.0));
  return std::min(1.0, p);
}

// A paired sign test of every solver against greedy: each answered run of
// the solver (instances x rcc x seeds) against greedy's answer on the same
// instance and rcc; ties dropped. One-sided p-values for "fewer views than
// greedy" and "more views than greedy" (runs of one instance over seeds are
// not independent, so the p-values are indicative).
std::string sign_test_section(const Table& t) {
  auto greedy = std::find_if(t.labels.items.begin(), t.labels.items.end(),
                             [&](const std::string& l) { return t.solver_of.at(l) == "greedy"; });
  if (greedy == t.labels.items.end()) return "";
  std::string md = fmt::format(
      "## Paired sign test against {}\n\nEvery answered run (instance × rcc × seed) against {}'s answer on the "
      "same instance and rcc; ties are dropped. p(fewer) is the one-sided p-value of \"uses fewer views than "
      "{}\", p(more) of \"uses more\". Runs of one instance over seeds are not independent: the p-values are "
      "indicative.\n\n| solver | runs | fewer | ties | more | p(fewer) | p(more) "
      "|\n|---|---:|---:|---:|---:|---:|---:|\n",
      *greedy, *greedy, *greedy);
  for (const auto& l : t.labels.items) {
    if (l == *greedy) continue;
    int fewer = 0, more = 0, ties = 0;
    for (const auto& [key, c] : t.cells) {
      const auto& [i, label, rcc] = key;
      const Cell* g = t.cell(i, *greedy, rcc);
      if (label != l || !g || g->objective.empty()) continue;
      const double base = best_of(*g);
      for (double v : c.objective) {
        const bool same = std::fabs(v - base) <= 1e-9 * std::max(1.0, std::fabs(base));
        (same ? ties : v < base ? fewer : more) += 1;
      }
    }
    if (fewer + more + ties == 0) continue;
    md += fmt::format("| {} | {} | {} | {} | {} | {:.3g} | {:.3g} |\n", l, fewer + more + ties, fewer, ties, more,
                      binomial_tail(fewer, fewer + more), binomial_tail(more, fewer + more));
  }
  return md + "\n";
}

}  // namespace

ReportSummary write_report(const ReportOptions& opt) {
  std::vector<json> recs = load_results(opt.results);
  if (recs.empty()) throw InputError(opt.results, "", "holds no records");
  const fs::path results_dir = results_dir_of(opt.results);
  fs::create_directories(opt.output_dir);
  ReportSummary sum;
  Output out{opt.output_dir, sum};
  const Table t = collect(std::move(recs));

  std::string md = header_section(t, opt.results);
  md +=
      "Cells give the views used (objective) as *best / mean ± sd* over seeds; a single number when one run "
      "(deterministic solvers run once). Every answer was re-checked by the independent verifier; failed runs show "
      "their status.\n\n";
  std::string table1 =
      "rcc,instance,label,solver,runs,answered,best,mean,sd,mean_time_s,mean_time_to_best_s,failures\n";
  for (double rcc : t.rccs) md += views_section(t, rcc, table1);
  md += sign_test_section(t);
  md += tours_section(t.records);
  if (!opt.reference.empty()) md += reference_section(t.records, opt.reference, sum.warnings);
  if (!opt.optima.empty()) md += orlib_section(t, opt.optima, out);
  md += failures_section(t.records);
  out.emit("table1.csv", table1);
  out.emit("runs.csv", runs_csv(t.records));
  if (opt.plots) md += write_plots(t, results_dir, out);
  out.emit("report.md", md);
  if (opt.format == "tex") out.emit("report-tables.tex", tables_tex(md));
  if (opt.format == "csv") {
    fs::create_directories(out.dir / "tables");
    for (const auto& [name, csv] : tables_csv(md)) out.emit(name, csv);
  }
  return sum;
}

int run_gnuplot(const std::string& script, const std::string& dir) {
  const CommandExit e = run_command(Command{{"gnuplot", script}, "gnuplot.log", true, dir}, 120.0);
  return e.code();
}

}  // namespace vp
