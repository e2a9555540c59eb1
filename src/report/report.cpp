#include "report/report.hpp"

#include "campaign/reference.hpp"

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


namespace {

struct Cell {
  std::vector<double> objective, time_s, time_to_best;
  std::vector<std::string> failures;
  std::vector<json> records;
};

// Keys in first-appearance order, so tables follow the campaign's order.
struct Ordered {
  std::vector<std::string> items;
  std::set<std::string> seen;
  void add(const std::string& s) {
    if (seen.insert(s).second) items.push_back(s);
  }
};

std::string num(double x) {
  if (std::fabs(x - std::round(x)) < 1e-9) return fmt::format("{:.0f}", x);
  return fmt::format("{:.2f}", x);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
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
        throw InputError(path, fmt::format("line {}", lineno), "the header needs columns \"instance\" and \"best_known\"");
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

}  // namespace

// "Gap to the reference values": per suite instance and rcc, each solver's best
// cover against the reference's certified lower bound (the optimum where it
// is proven). A record whose instance fingerprint differs from the
// reference's gets no gap, and a warning naming the instance.
static std::string reference_section(const std::vector<json>& recs, const std::string& path, std::vector<std::string>& warnings) {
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
  std::string md = fmt::format("## Gap to the reference values (from {}), in %\n\n"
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
      md += fmt::format(" {} ({:.1f}) |", num(it->second), 100.0 * (it->second - *row->lower_bound) / *row->lower_bound);
    }
    md += "\n";
  }
  return md + "\n";
}

ReportSummary write_report(const ReportOptions& opt) {
  std::vector<json> recs = load_results(opt.results);
  if (recs.empty()) throw InputError(opt.results, "", "holds no records");
  const fs::path results_dir = fs::is_directory(opt.results) ? fs::path(opt.results) : fs::path(opt.results).parent_path();
  const fs::path out(opt.output_dir);
  fs::create_directories(out);
  ReportSummary sum;
  auto emit = [&](const std::string& name, const std::string& content) {
    std::string p = (out / name).string();
    write_file_atomic(p, [&](std::ostream& o) { o << content; });
    sum.files.push_back(p);
  };

  Ordered instances, labels;
  std::set<double> rccs;
  std::map<std::tuple<std::string, std::string, double>, Cell> cells;  // (instance, label, rcc)
  std::map<std::string, std::string> solver_of;                         // label -> solver
  for (const auto& r : recs) {
    std::string inst = r.value("instance", "?"), label = r.value("label", "?"), st = r.value("status", "?");
    double rcc = r.value("rcc", 1.0);
    instances.add(inst);
    labels.add(label);
    rccs.insert(rcc);
    solver_of[label] = r.value("solver", label);
    // The RL agents' verified best-during-training answers get a row of their own.
    if (r.contains("best_during_training") && r["best_during_training"].is_object() &&
        r["best_during_training"].value("verified", false)) {
      std::string bl = label + " (best in training)";
      labels.add(bl);
      solver_of[bl] = r.value("solver", label);
      Cell& b = cells[{inst, bl, rcc}];
      b.objective.push_back(r["best_during_training"]["objective"].get<double>());
      b.time_s.push_back(r["time_s"].is_number() ? r["time_s"].get<double>() : 0.0);
      b.time_to_best.push_back(NAN);
    }
    Cell& c = cells[{inst, label, rcc}];
    c.records.push_back(r);
    if (answered(st) && r["objective"].is_number()) {
      c.objective.push_back(r["objective"].get<double>());
      c.time_s.push_back(r["time_s"].is_number() ? r["time_s"].get<double>() : r.value("wall_s", 0.0));
      c.time_to_best.push_back(r["time_to_best_s"].is_number() ? r["time_to_best_s"].get<double>() : NAN);
    } else {
      c.failures.push_back(st);
    }
  }
  const std::string campaign = recs.front().value("campaign", "?");
  const std::string commit = recs.front().value("commit", "?");

  // Reference per (instance, rcc): the proved optimum, else the best bound, and
  // the best answer any solver found.
  struct Ref {
    double best = INFINITY, bound = -INFINITY;
    bool optimal = false;
  };
  std::map<std::pair<std::string, double>, Ref> refs;
  for (const auto& r : recs) {
    if (!answered(r.value("status", ""))) continue;
    Ref& f = refs[{r["instance"].get<std::string>(), r["rcc"].get<double>()}];
    if (r["objective"].is_number()) f.best = std::min(f.best, r["objective"].get<double>());
    if (r["lower_bound"].is_number()) f.bound = std::max(f.bound, r["lower_bound"].get<double>());
    if (r["status"] == "OPTIMAL") f.optimal = true;
  }
  for (auto& [k, f] : refs)
    if (f.optimal) f.bound = f.best;

  // A Markdown table, rows solvers, columns instances; rows without any cell are left out.
  auto solver_table = [&](const std::string& title,
                          const std::function<std::optional<std::string>(const std::string&, const std::string&)>& cell) {
    std::string t = title + "\n\n| solver |";
    for (const auto& i : instances.items) t += " " + i + " |";
    t += "\n|---|";
    for (std::size_t k = 0; k < instances.items.size(); ++k) t += "---:|";
    t += "\n";
    for (const auto& l : labels.items) {
      std::string row = "| " + l + " |";
      bool any = false;
      for (const auto& i : instances.items) {
        auto c = cell(i, l);
        any = any || c.has_value();
        row += c ? " " + *c + " |" : " |";
      }
      if (any) t += row + "\n";
    }
    return t + "\n";
  };
  std::string md = fmt::format("# vpbench report: campaign '{}'\n\n{} records from `{}` (vpbench {}).\n\n", campaign,
                               recs.size(), opt.results, commit);
  md += "Cells give the views used (objective) as *best / mean* over seeds; a single number when one run "
        "(deterministic solvers run once). Every answer was re-checked by the independent verifier; failed runs show "
        "their status.\n\n";
  std::string csv1 = "rcc,instance,label,solver,runs,answered,best,mean,mean_time_s,mean_time_to_best_s,failures\n";
  for (double rcc : rccs) {
    md += fmt::format("## Views used at rcc = {} (Kaba Table 1 layout)\n\n| solver |", rcc_text(rcc));
    for (const auto& i : instances.items) md += " " + i + " |";
    md += "\n|---|";
    for (std::size_t k = 0; k < instances.items.size(); ++k) md += "---:|";
    md += "\n";
    for (const auto& l : labels.items) {
      bool any = false;
      std::string row = "| " + l + " |";
      for (const auto& i : instances.items) {
        auto it = cells.find({i, l, rcc});
        if (it == cells.end()) {
          row += " |";
          continue;
        }
        any = true;
        const Cell& c = it->second;
        std::string cell;
        if (!c.objective.empty()) {
          double best = *std::min_element(c.objective.begin(), c.objective.end());
          cell = c.objective.size() > 1 ? fmt::format("{} / {:.2f}", num(best), mean(c.objective)) : num(best);
        }
        if (!c.failures.empty())
          cell += fmt::format("{}({}×{})", cell.empty() ? "" : " ", c.failures.size(), c.failures[0]);
        row += " " + cell + " |";
        double best = c.objective.empty() ? NAN : *std::min_element(c.objective.begin(), c.objective.end());
        csv1 += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", rcc, csv_field(i), csv_field(l), solver_of[l],
                            std::max(c.records.size(), c.objective.size()), c.objective.size(), std::isnan(best) ? "" : num(best),
                            c.objective.empty() ? "" : fmt::format("{:.4f}", mean(c.objective)),
                            c.time_s.empty() ? "" : fmt::format("{:.4f}", mean(c.time_s)),
                            c.time_to_best.empty() ? "" : fmt::format("{:.4f}", mean(c.time_to_best)),
                            c.failures.size());
      }
      if (any) md += row + "\n";
    }
    md += "| **optimum or best bound** |";
    for (const auto& i : instances.items) {
      auto it = refs.find({i, rcc});
      if (it == refs.end()) md += " |";
      else if (it->second.optimal) md += fmt::format(" **{}** (proved) |", num(it->second.best));
      else if (std::isfinite(it->second.bound)) md += fmt::format(" ≥ {} |", num(it->second.bound));
      else md += " no bound |";
    }
    md += "\n\n";
    bool have_ref = false;
    for (const auto& i : instances.items)
      if (auto rf = refs.find({i, rcc}); rf != refs.end() && std::isfinite(rf->second.bound) && rf->second.bound > 0)
        have_ref = true;
    if (!have_ref)
      md += "No optimum or lower bound is known at this rcc (campaigns with ilp-cbc, lp-ipopt or lagrangian give one), "
            "so no gap table.\n\n";
    else {
    md += solver_table(fmt::format("### Gap to the optimum (or, *italic*, to the best bound) at rcc = {}, in %",
                                   rcc_text(rcc)),
                       [&](const std::string& i, const std::string& l) -> std::optional<std::string> {
                         auto it = cells.find({i, l, rcc});
                         auto rf = refs.find({i, rcc});
                         if (it == cells.end() || it->second.objective.empty() || rf == refs.end() ||
                             !std::isfinite(rf->second.bound) || rf->second.bound <= 0)
                           return std::nullopt;
                         double best = *std::min_element(it->second.objective.begin(), it->second.objective.end());
                         double gap = 100.0 * (best - rf->second.bound) / rf->second.bound;
                         return rf->second.optimal ? fmt::format("{:.1f}", gap) : fmt::format("*{:.1f}*", gap);
                       });
    }
    md += solver_table(fmt::format("### Time at rcc = {}: mean seconds to the best answer / in total", rcc_text(rcc)),
                       [&](const std::string& i, const std::string& l) -> std::optional<std::string> {
                         auto it = cells.find({i, l, rcc});
                         if (it == cells.end() || it->second.time_s.empty()) return std::nullopt;
                         return fmt::format("{:.3f} / {:.3f}", mean(it->second.time_to_best), mean(it->second.time_s));
                       });
    md += "\n";
  }

  // Tour stage (when the campaign had one): flight length and coverage per metre.
  bool tours = std::any_of(recs.begin(), recs.end(), [](const json& r) { return r.contains("tour") && r["tour"].is_object(); });
  if (tours) {
    md += "## Tours: total length / longest robot tour, distance to 90 % coverage, coverage within the travel budget\n\n"
          "| instance | rcc | solver | views | total length | max length | to 90 % | final coverage | within budget |\n"
          "|---|---:|---|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& r : recs) {
      if (!r.contains("tour") || !r["tour"].is_object()) continue;
      const json& t = r["tour"];
      auto f = [&](const char* k) { return t.contains(k) && t[k].is_number() ? fmt::format("{:.2f}", t[k].get<double>()) : std::string("-"); };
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
    md += "\n";
  }

  if (!opt.reference.empty()) md += reference_section(recs, opt.reference, sum.warnings);

  // OR-Library: gaps to the best-known values.
  if (!opt.optima.empty()) {
    auto optima = read_optima(opt.optima);
    md += fmt::format("## Gap to the best-known value (from {}), in %\n\n| instance | best known |", opt.optima);
    for (const auto& l : labels.items) md += " " + l + " |";
    md += "\n|---|---:|";
    for (std::size_t k = 0; k < labels.items.size(); ++k) md += "---:|";
    md += "\n";
    std::string csv = "instance,rcc,best_known,label,best,gap_percent\n";
    std::map<std::string, std::vector<double>> gaps;
    for (const auto& i : instances.items) {
      auto o = optima.find(i);
      if (o == optima.end()) continue;
      md += fmt::format("| {} | {} |", i, num(o->second));
      for (const auto& l : labels.items) {
        auto it = cells.find({i, l, 1.0});
        if (it == cells.end() || it->second.objective.empty()) {
          md += " - |";
          continue;
        }
        double best = *std::min_element(it->second.objective.begin(), it->second.objective.end());
        double gap = 100.0 * (best - o->second) / o->second;
        gaps[l].push_back(gap);
        md += fmt::format(" {} ({:.2f}) |", num(best), gap);
        csv += fmt::format("{},1,{},{},{},{:.4f}\n", csv_field(i), o->second, csv_field(l), num(best), gap);
      }
      md += "\n";
    }
    md += "| **mean gap** | |";
    for (const auto& l : labels.items) md += gaps[l].empty() ? " - |" : fmt::format(" {:.2f} |", mean(gaps[l]));
    md += "\n\n";
    emit("orlib-gaps.csv", csv);
  }

  // Failures, listed so none goes unnoticed.
  std::string fails;
  for (const auto& r : recs)
    if (!answered(r.value("status", "")))
      fails += fmt::format("| {} | {} | {} | {} | {} | {} |\n", r.value("instance", ""), r.value("label", ""),
                           rcc_text(r.value("rcc", 1.0)), r.value("seed", 0), r.value("status", ""),
                           r.value("message", ""));
  md += fails.empty() ? "No failed run.\n" : "## Runs without a valid answer\n\n| instance | solver | rcc | seed | status | message |\n|---|---|---:|---:|---|---|\n" + fails;

  std::string runs_csv = "run_id,instance,label,solver,rcc,seed,status,objective,lower_bound,coverage,time_s,"
                         "time_to_best_s,memory_peak_mb,host,commit\n";
  for (const auto& r : recs) {
    auto v = [&](const char* k) -> std::string {
      if (!r.contains(k) || r[k].is_null()) return "";
      if (r[k].is_string()) return csv_field(r[k].get<std::string>());
      return r[k].dump();
    };
    runs_csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", v("run_id"), v("instance"), v("label"),
                            v("solver"), v("rcc"), v("seed"), v("status"), v("objective"), v("lower_bound"), v("coverage"),
                            v("time_s"), v("time_to_best_s"), v("memory_peak_mb"), v("host"), v("commit"));
  }
  emit("table1.csv", csv1);
  emit("runs.csv", runs_csv);

  if (opt.plots) {
    const fs::path pd = out / "plots";
    fs::create_directories(pd);
    std::vector<std::pair<std::string, std::string>> plots;  // (png, script)
    auto solution_of = [&](const json& r) -> std::optional<Solution> {
      if (!r.contains("solution") || !r["solution"].is_string()) return std::nullopt;
      fs::path p = results_dir / r["solution"].get<std::string>();
      if (!fs::exists(p)) return std::nullopt;
      try {
        return read_solution(p.string());
      } catch (const InputError&) {
        return std::nullopt;
      }
    };
    std::string md_plots = "\n## Plots\n\n";
    // Kaba Fig. 7: mean views over instances (and seeds) versus rcc, per method.
    if (rccs.size() > 1) {
      std::string dat, plot_cmds;
      int idx = 0;
      for (const auto& l : labels.items) {
        std::string block;
        for (double rcc : rccs) {
          std::vector<double> all;
          for (const auto& i : instances.items) {
            auto it = cells.find({i, l, rcc});
            if (it != cells.end()) all.insert(all.end(), it->second.objective.begin(), it->second.objective.end());
          }
          if (!all.empty()) block += fmt::format("{} {}\n", rcc, mean(all));
        }
        if (block.empty()) continue;
        dat += "# " + l + "\n" + block + "\n\n";
        plot_cmds += fmt::format("{}'fig7.dat' index {} with linespoints title {}", idx ? ", " : "", idx, gp_quote(l));
        ++idx;
      }
      emit("plots/fig7.dat", dat);
      plots.push_back({"fig7-views-vs-rcc.png",
                       "set xlabel 'relative coverage criterion (rcc)'\nset ylabel 'mean views used'\nset key left top\n"
                       "set title 'Views versus RCC (Kaba Fig. 7)'\nplot " + plot_cmds + "\n"});
    }
    // Views per instance per solver, at each rcc: clustered bars of the best answer.
    for (double rcc : rccs) {
      std::string dat = "instance";
      for (const auto& l : labels.items) dat += fmt::format(" \"{}\"", l);
      dat += "\n";
      for (const auto& i : instances.items) {
        dat += fmt::format("\"{}\"", i);
        for (const auto& l : labels.items) {
          auto it = cells.find({i, l, rcc});
          dat += (it == cells.end() || it->second.objective.empty())
                     ? std::string(" NaN")
                     : fmt::format(" {}", num(*std::min_element(it->second.objective.begin(), it->second.objective.end())));
        }
        dat += "\n";
      }
      std::string name = fmt::format("views-rcc{}", rcc_text(rcc));
      emit("plots/" + name + ".dat", dat);
      plots.push_back({name + ".png",
                       fmt::format("set style data histograms\nset style histogram clustered gap 1\nset style fill solid "
                                   "0.8 border -1\nset yrange [0:*]\nset key outside right\nset ylabel 'views used (best)'\nset xtics "
                                   "rotate by -30\nset title 'Views per instance, rcc = {}'\nplot for [c=2:{}] '{}.dat' "
                                   "using c:xtic(1) title columnheader(c)\n",
                                   rcc_text(rcc), labels.items.size() + 1, name)});
    }
    // Quality versus time per solver (first seed), per instance and rcc.
    for (double rcc : rccs)
      for (const auto& i : instances.items) {
        const std::string name = fmt::format("quality-{}-rcc{}", i, rcc_text(rcc));
        std::string dat, cmds;
        int idx = 0;
        for (const auto& l : labels.items) {
          auto it = cells.find({i, l, rcc});
          if (it == cells.end()) continue;
          std::optional<Solution> sol;
          for (const auto& r : it->second.records)
            if (answered(r.value("status", "")) && (sol = solution_of(r))) break;
          if (!sol) continue;
          std::string block;
          for (const auto& tp : sol->trace)
            if (std::isfinite(tp.objective)) block += fmt::format("{} {}\n", std::max(tp.time_s, 1e-4), tp.objective);
          block += fmt::format("{} {}\n", std::max(sol->time_s, 1e-4), sol->objective);
          dat += "# " + l + "\n" + block + "\n\n";
          cmds += fmt::format("{}'{}.dat' index {} with steps title {}", idx ? ", " : "", name, idx, gp_quote(l));
          ++idx;
        }
        if (!idx) continue;
        emit("plots/" + name + ".dat", dat);
        plots.push_back({name + ".png", fmt::format("set logscale x\nset xlabel 'seconds'\nset ylabel 'best objective'\n"
                                                    "set key outside right\nset title 'Quality versus time: {}, rcc = {}'\n"
                                                    "plot {}\n", i, rcc_text(rcc), cmds)});
      }
    // Kaba Fig. 6: learning curves of the RL agents (first seed of each).
    for (double rcc : rccs)
      for (const auto& i : instances.items) {
        const std::string name = fmt::format("learning-{}-rcc{}", i, rcc_text(rcc));
        std::string dat, cmds;
        int idx = 0;
        for (const auto& l : labels.items) {
          auto it = cells.find({i, l, rcc});
          if (it == cells.end()) continue;
          for (const auto& r : it->second.records) {
            auto sol = answered(r.value("status", "")) ? solution_of(r) : std::nullopt;
            if (!sol || !sol->extra.contains("learning_curve")) continue;
            std::string block;
            for (const auto& p : sol->extra["learning_curve"]["points"])
              if (p.is_array() && p.size() >= 2 && p[1].is_number())
                block += fmt::format("{} {}\n", p[0].get<double>(), p[1].get<double>());
            if (block.empty()) break;
            dat += "# " + l + "\n" + block + "\n\n";
            cmds += fmt::format("{}'{}.dat' index {} with lines title {}", idx ? ", " : "", name, idx, gp_quote(l));
            ++idx;
            break;
          }
        }
        if (!idx) continue;
        emit("plots/" + name + ".dat", dat);
        plots.push_back({name + ".png", fmt::format("set xlabel 'episode'\nset ylabel 'views per episode (mean)'\n"
                                                    "set title 'Learning curves (Kaba Fig. 6): {}, rcc = {}'\nplot {}\n",
                                                    i, rcc_text(rcc), cmds)});
      }
    bool gnuplot_missing = false;
    for (const auto& [png, body] : plots) {
      std::string script = (pd / (png.substr(0, png.size() - 4) + ".gp")).string();
      std::string full = fmt::format("set terminal pngcairo size 1000,600 noenhanced\nset output {}\nset grid\n{}",
                                     gp_quote(png), body);
      write_file_atomic(script, [&](std::ostream& o) { o << full; });
      if (gnuplot_missing) continue;
      int rc = run_gnuplot(fs::path(script).filename().string(), pd.string());
      if (rc == 127) {
        gnuplot_missing = true;
        sum.warnings.push_back("gnuplot not found: the plot data and scripts are in " + pd.string() +
                               " but no PNG was drawn (Debian package gnuplot-nox)");
      } else if (rc != 0) {
        sum.warnings.push_back(fmt::format("gnuplot failed on {} (status {})", script, rc));
      } else {
        sum.files.push_back((pd / png).string());
        md_plots += fmt::format("![{}](plots/{})\n\n", png, png);
      }
    }
    md += md_plots;
  }
  emit("report.md", md);
  return sum;
}

int run_gnuplot(const std::string& script, const std::string& dir) {
  const CommandExit e = run_command(Command{{"gnuplot", script}, "gnuplot.log", true, dir}, 120.0);
  return e.code();
}

}  // namespace vp
