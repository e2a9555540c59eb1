// The report's plots, in the papers' figures where they have one: Kaba Fig. 7
// (views versus rcc), the gap to the best answer per instance and its spread
// over seeds, performance profiles (Dolan and More 2002), quality and bound
// versus time, Kaba Fig. 6 (the RL agents' learning curves) and Fig. 8
// (estimated against actual return). Objectives are compared on an instance
// only as ratios to the best answer found there, never averaged raw across
// instances. Each plot is a .dat and a .gp file in plots/, drawn to PNG and
// SVG by gnuplot when it is installed; a solver label keeps its colour and
// marker in every plot (Okabe and Ito's colour-blind-safe palette).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "campaign/records.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "report/report_data.hpp"
#include "solution/solution.hpp"

namespace vp::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Plot {
  std::string png, script;  // the image's name, the gnuplot commands after the common header
};

// The best answer any run found on (instance, rcc): what the plots divide by.
double best_found(const Table& t, const std::string& instance, double rcc) {
  const Ref* r = t.ref(instance, rcc);
  return r && std::isfinite(r->best) && r->best > 0 ? r->best : NAN;
}

// "lt N" of a label: its place in the campaign's order, in every plot.
int line_type(const Table& t, const std::string& label) {
  const auto& items = t.labels.items;
  return static_cast<int>(std::find(items.begin(), items.end(), label) - items.begin()) + 1;
}

// Each answered run's objective over the best found on its instance.
std::vector<double> ratios(const Table& t, const std::string& label, double rcc) {
  std::vector<double> out;
  for (const auto& i : t.instances.items)
    if (const Cell* c = t.cell(i, label, rcc))
      for (double v : c->objective)
        if (const double b = best_found(t, i, rcc); std::isfinite(b)) out.push_back(v / b);
  return out;
}

// Kaba Fig. 7: per method, the mean over instances (and seeds) of the views
// used relative to the best answer found on the instance, versus rcc; the
// agents' plans, as in the paper (not their training bests).
void fig7(const Table& t, Output& out, std::vector<Plot>& plots) {
  if (t.rccs.size() < 2) return;
  std::string dat, cmds;
  int idx = 0;
  for (const auto& l : t.labels.items) {
    if (is_training_best(l)) continue;
    std::string block;
    for (double rcc : t.rccs)
      if (const std::vector<double> r = ratios(t, l, rcc); !r.empty()) block += fmt::format("{} {}\n", rcc, mean(r));
    if (block.empty()) continue;
    dat += "# " + l + "\n" + block + "\n\n";
    cmds += fmt::format("{}'fig7.dat' index {} with linespoints lt {} title {}", idx ? ", " : "", idx, line_type(t, l),
                        gp_quote(l));
    ++idx;
  }
  out.emit("plots/fig7.dat", dat);
  plots.push_back(
      {"fig7-views-vs-rcc.png",
       "set xlabel 'relative coverage criterion (rcc)'\nset ylabel 'objective / best found on the instance (mean)'\n"
       "set key outside right\nset offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n"
       "set title 'Views versus rcc (Kaba Fig. 7)'\nplot " +
           cmds + "\n"});
}

// Per rcc: the gap of each solver's best answer to the best found, per
// instance (clustered bars, in %), and the spread of every run's gap over
// instances and seeds (box plots).
void gap_bars_and_boxes(const Table& t, Output& out, std::vector<Plot>& plots) {
  for (double rcc : t.rccs) {
    std::string dat = "instance";
    for (const auto& l : t.labels.items) dat += fmt::format(" \"{}\"", l);
    dat += "\n";
    bool rows = false;
    for (const auto& i : t.instances.items) {
      const double b = best_found(t, i, rcc);
      if (!std::isfinite(b)) continue;  // no answer at this rcc
      rows = true;
      dat += fmt::format("\"{}\"", i);
      for (const auto& l : t.labels.items) {
        const Cell* c = t.cell(i, l, rcc);
        dat += (!c || c->objective.empty()) ? std::string(" NaN") : fmt::format(" {:.4f}", 100 * (best_of(*c) / b - 1));
      }
      dat += "\n";
    }
    if (!rows) continue;
    const std::string name = fmt::format("gap-rcc{}", rcc_text(rcc));
    out.emit("plots/" + name + ".dat", dat);
    // Bars keep their label's colour; past the eighth label a fill pattern
    // (not a dash) tells them apart (gnuplot's hatchings; 3 is solid).
    static constexpr int kPatterns[] = {2, 4, 5, 6, 7, 1};
    std::string bars;
    for (std::size_t k = 0; k < t.labels.items.size(); ++k)
      bars += fmt::format("{}'{}.dat' using {}:xtic(1) title columnheader({}) lt {} dt 1 fs {} border -1",
                          k ? ", " : "", name, k + 2, k + 2, k + 1,
                          k < 8 ? std::string("solid 0.8") : fmt::format("pattern {}", kPatterns[(k - 8) % 6]));
    plots.push_back(
        {name + ".png",
         fmt::format("set style data histograms\nset style histogram clustered gap 1\nset yrange [0:*]\n"
                     "set key outside right\nset ylabel 'gap to the best found, %'\nset xtics rotate by -30\n"
                     "set title 'Best answer per instance against the best found, rcc = {}'\nplot {}\n",
                     rcc_text(rcc), bars)});
    std::string box, xtics, cmds;
    int idx = 0;
    for (const auto& l : t.labels.items) {
      const std::vector<double> r = ratios(t, l, rcc);
      if (r.empty()) continue;
      box += "# " + l + "\n";
      for (double v : r) box += fmt::format("{:.4f}\n", 100 * (v - 1));
      box += "\n\n";
      xtics += fmt::format("{}{} {}", idx ? ", " : "", gp_quote(l), idx + 1);
      cmds += fmt::format("{}'{}.dat' index {} using ({}):1 with boxplot lt {} notitle", idx ? ", " : "", "box-" + name,
                          idx, idx + 1, line_type(t, l));
      ++idx;
    }
    if (!idx) continue;
    out.emit("plots/box-" + name + ".dat", box);
    plots.push_back({"box-" + name + ".png",
                     fmt::format("set style fill solid 0.5 border -1\nset style boxplot outliers pointtype 7\n"
                                 "set xtics ({}) rotate by -30\nset xrange [0.3:{}.7]\nset yrange [0:*]\n"
                                 "set ylabel 'gap to the best found, %'\nset offsets 0, 0, graph 0.05, 0\n"
                                 "set title 'Every run (instances x seeds), rcc = {}'\nplot {}\n",
                                 xtics, idx, rcc_text(rcc), cmds)});
  }
}

// Dolan-More performance profiles: per solver, the fraction of the
// (instance, rcc) problems on which its mean objective over seeds is within
// a factor tau of the best mean of any solver; a solver without an answer
// never reaches the problem.
void profile(const Table& t, Output& out, std::vector<Plot>& plots) {
  std::map<std::pair<std::string, double>, double> best;
  for (const auto& [key, c] : t.cells) {
    const auto& [i, l, rcc] = key;
    if (c.objective.empty()) continue;
    const auto [it, fresh] = best.try_emplace({i, rcc}, mean(c.objective));
    if (!fresh) it->second = std::min(it->second, mean(c.objective));
  }
  if (best.size() < 2) return;
  std::string dat, cmds;
  double widest = 1;
  int idx = 0;
  for (const auto& l : t.labels.items) {
    std::vector<double> r;
    for (const auto& [problem, b] : best)
      if (const Cell* c = t.cell(problem.first, l, problem.second); c && !c->objective.empty() && b > 0)
        r.push_back(mean(c->objective) / b);
    if (r.empty()) continue;
    std::sort(r.begin(), r.end());
    widest = std::max(widest, r.back());
    std::string block = "1 0\n";
    for (std::size_t k = 0; k < r.size(); ++k)
      block += fmt::format("{:.6f} {:.6f}\n", r[k], static_cast<double>(k + 1) / static_cast<double>(best.size()));
    dat += "# " + l + "\n" + block + "\n\n";
    cmds += fmt::format("{}'profile-objective.dat' index {} with steps lt {} title {}", idx ? ", " : "", idx,
                        line_type(t, l), gp_quote(l));
    ++idx;
  }
  out.emit("plots/profile-objective.dat", dat);
  plots.push_back(
      {"profile-objective.png",
       fmt::format("set xlabel 'tau (mean objective / best mean on the problem)'\nset ylabel 'fraction of problems "
                   "within tau'\nset xrange [1:{:.4f}]\nset yrange [0:1.05]\nset key outside right\n"
                   "set title 'Performance profile over {} (instance, rcc) problems (Dolan and More)'\nplot {}\n",
                   1 + 1.05 * (widest - 1) + 1e-3, best.size(), cmds)});
}

// The solution of an answered record, when its file is there and reads.
std::optional<Solution> solution_of(const json& r, const fs::path& results_dir) {
  if (!answered(r.value("status", ""))) return std::nullopt;
  return solution_of_record(r, results_dir);
}

// A curve per label of one (instance, rcc), from the first record of the
// label whose solution `curve` turns into data lines (empty: no curve).
using CurveOf = std::string (*)(const Solution&);
struct Curves {
  std::string dat, cmds;
  int count = 0;
};
// Whether a run has a lower bound to draw (its quality curve's third column).
bool has_bound(const Solution& sol) {
  return sol.lower_bound ||
         std::any_of(sol.trace.begin(), sol.trace.end(), [](const TracePoint& tp) { return tp.bound; });
}

Curves curves(const Table& t, const std::string& i, double rcc, const fs::path& results_dir, const std::string& name,
              const char* style, CurveOf curve, bool style_bound) {
  Curves c;
  for (const auto& l : t.labels.items) {
    const Cell* cell = t.cell(i, l, rcc);
    if (!cell) continue;
    for (const auto& r : cell->records) {
      const auto sol = solution_of(r, results_dir);
      if (!sol) continue;
      const std::string block = curve(*sol);
      if (block.empty()) continue;
      c.dat += "# " + l + "\n" + block + "\n\n";
      c.cmds += fmt::format("{}'{}.dat' index {} with {} lt {} title {}", c.count ? ", " : "", name, c.count, style,
                            line_type(t, l), gp_quote(l));
      if (style_bound && has_bound(*sol))
        c.cmds += fmt::format(", '{}.dat' index {} using 1:3 with steps lt {} dt 3 lw 1.5 title {}", name, c.count,
                              line_type(t, l), gp_quote(l + " (bound)"));
      ++c.count;
      break;
    }
  }
  return c;
}

// "time objective bound" per trace point with an objective (NaN for no
// bound), ending at the run's end with its answer and last bound.
std::string quality_curve(const Solution& sol) {
  std::string block;
  auto bound = [](const std::optional<double>& b) { return b ? fmt::format("{}", *b) : std::string("NaN"); };
  std::optional<double> last;
  for (const auto& tp : sol.trace) {
    if (tp.bound) last = tp.bound;
    if (std::isfinite(tp.objective))
      block += fmt::format("{} {} {}\n", std::max(tp.time_s, 1e-4), tp.objective, bound(tp.bound));
  }
  if (sol.lower_bound) last = sol.lower_bound;
  return block + fmt::format("{} {} {}\n", std::max(sol.time_s, 1e-4), sol.objective, bound(last));
}

// Kaba Fig. 8: the value the agent estimated for each state its policy
// visited against the return that followed (value_analysis).
std::string value_points(const Solution& sol) {
  std::string block;
  if (!sol.extra.contains("value_analysis")) return block;
  for (const auto& p : sol.extra["value_analysis"].value("points", json::array()))
    if (p.is_array() && p.size() >= 2 && p[0].is_number() && p[1].is_number())
      block += fmt::format("{} {}\n", p[0].get<double>(), p[1].get<double>());
  return block;
}

std::string learning_curve(const Solution& sol) {
  std::string block;
  if (!sol.extra.contains("learning_curve")) return block;
  for (const auto& p : sol.extra["learning_curve"]["points"])
    if (p.is_array() && p.size() >= 2 && p[1].is_number())
      block += fmt::format("{} {}\n", p[0].get<double>(), p[1].get<double>());
  return block;
}

// Whether every answer on the instance costs a whole number (the objective
// is then a count of views where costs are 1, and ticks are integers).
bool whole_objectives(const Table& t, const std::string& instance) {
  for (const auto& r : t.records)
    if (r.value("instance", "") == instance && r["objective"].is_number() &&
        r["objective"].get<double>() != std::round(r["objective"].get<double>()))
      return false;
  return true;
}

// Integer y tics for a quality plot whose objectives are whole numbers in a
// narrow range (gnuplot would put ticks at halves).
std::string integer_ticks(const std::string& dat, bool quality) {
  if (!quality) return "";
  std::istringstream in(dat);
  std::string line;
  double lo = INFINITY, hi = -INFINITY;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    double time = 0, objective = 0;
    if (line.empty() || line[0] == '#' || !(l >> time >> objective)) continue;
    if (objective != std::round(objective)) return "";
    lo = std::min(lo, objective);
    hi = std::max(hi, objective);
  }
  return hi - lo <= 20 ? "set ytics 1\nset format y '%.0f'\n" : "set format y '%g'\n";
}

// Quality and bound versus time per solver (first answered run), Kaba
// Fig. 6 (the RL agents' learning curves) and Fig. 8 (first run of each),
// per instance and rcc.
void per_instance_curves(const Table& t, const fs::path& results_dir, Output& out, std::vector<Plot>& plots) {
  struct Kind {
    const char* prefix;
    const char* style;
    CurveOf curve;
    bool bounds;
    const char* axes_and_title;  // gnuplot lines before "plot"; {0} instance, {1} rcc, {2} objective's name
  };
  const Kind kinds[] = {
      {"quality", "steps", quality_curve, true,
       "set logscale x\nset xlabel 'seconds'\nset ylabel 'best {2}; lower bound dotted'\n"
       "set key outside right\nset offsets 0, graph 0.02, graph 0.05, graph 0.05\n"
       "set title 'Quality versus time: {0}, rcc = {1}'\n"},
      {"learning", "lines", learning_curve, false,
       "set xlabel 'episode'\nset ylabel 'views per episode (mean)'\nset key outside right\n"
       "set title 'Learning curves (Kaba Fig. 6): {0}, rcc = {1}'\n"},
      {"fig8", "points ps 0.6", value_points, false,
       "set xlabel 'estimated return'\nset ylabel 'actual return'\nset key outside right\n"
       "set title 'Estimated against actual return (Kaba Fig. 8): {0}, rcc = {1}'\n"},
  };
  for (const Kind& k : kinds)
    for (double rcc : t.rccs)
      for (const auto& i : t.instances.items) {
        const std::string name = fmt::format("{}-{}-rcc{}", k.prefix, i, rcc_text(rcc));
        const Curves c = curves(t, i, rcc, results_dir, name, k.style, k.curve, k.bounds);
        if (!c.count) continue;
        out.emit("plots/" + name + ".dat", c.dat);
        const std::string extra =
            std::string(k.prefix) == "fig8" ? ", x with lines lc rgb '#999999' title 'y = x'" : "";
        plots.push_back({name + ".png", fmt::format(fmt::runtime(k.axes_and_title), i, rcc_text(rcc),
                                                    whole_objectives(t, i) ? "views" : "objective") +
                                            integer_ticks(c.dat, k.bounds) + "plot " + c.cmds + extra + "\n"});
      }
}

// Okabe and Ito's eight colours (yellow last: the faintest on white), each
// label's line type also differing in
// marker and, past the eighth, in dash pattern (dash-dot, then
// dash-dot-dot; dotted is kept for bounds).
std::string palette() {
  static const char* const colours[] = {"#000000", "#E69F00", "#56B4E9", "#009E73",
                                        "#0072B2", "#D55E00", "#CC79A7", "#F0E442"};
  std::string lines;
  for (int k = 0; k < 24; ++k)
    lines += fmt::format("set linetype {} lc rgb '{}' lw 2 pt {} ps 1.2 dt {}\n", k + 1, colours[k % 8], k % 13 + 1,
                         k < 8    ? 1
                         : k < 16 ? 4
                                  : 5);
  return lines;
}

// Writes each plot's script and draws it, PNG and SVG; the Markdown that
// shows the PNGs.
std::string draw(const std::vector<Plot>& plots, const fs::path& pd, Output& out) {
  std::string md = "\n## Plots\n\n";
  bool gnuplot_missing = false;
  for (const auto& p : plots) {
    const std::string script = (pd / (p.png.substr(0, p.png.size() - 4) + ".gp")).string();
    const std::string svg = p.png.substr(0, p.png.size() - 4) + ".svg";
    const std::string full = fmt::format(
        "set terminal pngcairo size 1000,600 noenhanced\nset output {}\nset grid\n{}{}"
        "set terminal svg size 1000,600 dynamic noenhanced\nset output {}\nreplot\n",
        gp_quote(p.png), palette(), p.script, gp_quote(svg));
    write_file_atomic(script, [&](std::ostream& o) { o << full; });
    if (gnuplot_missing) continue;
    const int rc = run_gnuplot(fs::path(script).filename().string(), pd.string());
    if (rc == 127) {
      gnuplot_missing = true;
      out.sum.warnings.push_back("gnuplot not found: the plot data and scripts are in " + pd.string() +
                                 " but no PNG was drawn (Debian package gnuplot-nox)");
    } else if (rc != 0) {
      out.sum.warnings.push_back(fmt::format("gnuplot failed on {} (status {})", script, rc));
    } else {
      out.sum.files.push_back((pd / p.png).string());
      out.sum.files.push_back((pd / svg).string());
      md += fmt::format("![{}](plots/{})\n\n", p.png, p.png);
    }
  }
  return md;
}

}  // namespace

std::string write_plots(const Table& t, const fs::path& results_dir, Output& out) {
  const fs::path pd = out.dir / "plots";
  fs::create_directories(pd);
  std::vector<Plot> plots;
  fig7(t, out, plots);
  gap_bars_and_boxes(t, out, plots);
  profile(t, out, plots);
  per_instance_curves(t, results_dir, out, plots);
  return draw(plots, pd, out);
}

}  // namespace vp::report
