// The report's plots, in the papers' figures where they have one: Kaba Fig. 7
// (mean views versus rcc), views per instance, quality versus time, Kaba
// Fig. 6 (the RL agents' learning curves). Each plot is a .dat and a .gp file
// in plots/, drawn to PNG by gnuplot when it is installed.
#include <fmt/format.h>

#include <cmath>
#include <optional>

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

// Kaba Fig. 7: mean views over instances (and seeds) versus rcc, per method.
void fig7(const Table& t, Output& out, std::vector<Plot>& plots) {
  if (t.rccs.size() < 2) return;
  std::string dat, cmds;
  int idx = 0;
  for (const auto& l : t.labels.items) {
    std::string block;
    for (double rcc : t.rccs) {
      std::vector<double> all;
      for (const auto& i : t.instances.items)
        if (const Cell* c = t.cell(i, l, rcc)) all.insert(all.end(), c->objective.begin(), c->objective.end());
      if (!all.empty()) block += fmt::format("{} {}\n", rcc, mean(all));
    }
    if (block.empty()) continue;
    dat += "# " + l + "\n" + block + "\n\n";
    cmds += fmt::format("{}'fig7.dat' index {} with linespoints title {}", idx ? ", " : "", idx, gp_quote(l));
    ++idx;
  }
  out.emit("plots/fig7.dat", dat);
  plots.push_back({"fig7-views-vs-rcc.png",
                   "set xlabel 'relative coverage criterion (rcc)'\nset ylabel 'mean views used'\nset key left top\n"
                   "set title 'Views versus RCC (Kaba Fig. 7)'\nplot " +
                       cmds + "\n"});
}

// Views per instance per solver, at each rcc: clustered bars of the best answer.
void views_bars(const Table& t, Output& out, std::vector<Plot>& plots) {
  for (double rcc : t.rccs) {
    std::string dat = "instance";
    for (const auto& l : t.labels.items) dat += fmt::format(" \"{}\"", l);
    dat += "\n";
    for (const auto& i : t.instances.items) {
      dat += fmt::format("\"{}\"", i);
      for (const auto& l : t.labels.items) {
        const Cell* c = t.cell(i, l, rcc);
        dat += (!c || c->objective.empty()) ? std::string(" NaN") : fmt::format(" {}", num(best_of(*c)));
      }
      dat += "\n";
    }
    const std::string name = fmt::format("views-rcc{}", rcc_text(rcc));
    out.emit("plots/" + name + ".dat", dat);
    plots.push_back(
        {name + ".png",
         fmt::format(
             "set style data histograms\nset style histogram clustered gap 1\nset style fill solid "
             "0.8 border -1\nset yrange [0:*]\nset key outside right\nset ylabel 'views used (best)'\nset xtics "
             "rotate by -30\nset title 'Views per instance, rcc = {}'\nplot for [c=2:{}] '{}.dat' "
             "using c:xtic(1) title columnheader(c)\n",
             rcc_text(rcc), t.labels.items.size() + 1, name)});
  }
}

// The solution file a record names, when it is there and reads.
std::optional<Solution> solution_of(const json& r, const fs::path& results_dir) {
  if (!answered(r.value("status", "")) || !r.contains("solution") || !r["solution"].is_string()) return std::nullopt;
  const fs::path p = results_dir / r["solution"].get<std::string>();
  if (!fs::exists(p)) return std::nullopt;
  try {
    return read_solution(p.string());
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// A curve per label of one (instance, rcc), from the first record of the
// label whose solution `curve` turns into data lines (empty: no curve).
using CurveOf = std::string (*)(const Solution&);
struct Curves {
  std::string dat, cmds;
  int count = 0;
};
Curves curves(const Table& t, const std::string& i, double rcc, const fs::path& results_dir, const std::string& name,
              const char* style, CurveOf curve) {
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
      c.cmds +=
          fmt::format("{}'{}.dat' index {} with {} title {}", c.count ? ", " : "", name, c.count, style, gp_quote(l));
      ++c.count;
      break;
    }
  }
  return c;
}

std::string quality_curve(const Solution& sol) {
  std::string block;
  for (const auto& tp : sol.trace)
    if (std::isfinite(tp.objective)) block += fmt::format("{} {}\n", std::max(tp.time_s, 1e-4), tp.objective);
  return block + fmt::format("{} {}\n", std::max(sol.time_s, 1e-4), sol.objective);
}

std::string learning_curve(const Solution& sol) {
  std::string block;
  if (!sol.extra.contains("learning_curve")) return block;
  for (const auto& p : sol.extra["learning_curve"]["points"])
    if (p.is_array() && p.size() >= 2 && p[1].is_number())
      block += fmt::format("{} {}\n", p[0].get<double>(), p[1].get<double>());
  return block;
}

// Quality versus time per solver (first answered run), and Kaba Fig. 6: the
// RL agents' learning curves (first run of each), per instance and rcc.
void per_instance_curves(const Table& t, const fs::path& results_dir, Output& out, std::vector<Plot>& plots) {
  struct Kind {
    const char* prefix;
    const char* style;
    CurveOf curve;
    const char* axes_and_title;  // gnuplot lines before "plot"; {0} instance, {1} rcc
  };
  const Kind kinds[] = {
      {"quality", "steps", quality_curve,
       "set logscale x\nset xlabel 'seconds'\nset ylabel 'best objective'\n"
       "set key outside right\nset title 'Quality versus time: {0}, rcc = {1}'\n"},
      {"learning", "lines", learning_curve,
       "set xlabel 'episode'\nset ylabel 'views per episode (mean)'\n"
       "set title 'Learning curves (Kaba Fig. 6): {0}, rcc = {1}'\n"},
  };
  for (const Kind& k : kinds)
    for (double rcc : t.rccs)
      for (const auto& i : t.instances.items) {
        const std::string name = fmt::format("{}-{}-rcc{}", k.prefix, i, rcc_text(rcc));
        const Curves c = curves(t, i, rcc, results_dir, name, k.style, k.curve);
        if (!c.count) continue;
        out.emit("plots/" + name + ".dat", c.dat);
        plots.push_back(
            {name + ".png", fmt::format(fmt::runtime(k.axes_and_title), i, rcc_text(rcc)) + "plot " + c.cmds + "\n"});
      }
}

// Writes each plot's script and draws it; the Markdown that shows the PNGs.
std::string draw(const std::vector<Plot>& plots, const fs::path& pd, Output& out) {
  std::string md = "\n## Plots\n\n";
  bool gnuplot_missing = false;
  for (const auto& p : plots) {
    const std::string script = (pd / (p.png.substr(0, p.png.size() - 4) + ".gp")).string();
    const std::string full = fmt::format("set terminal pngcairo size 1000,600 noenhanced\nset output {}\nset grid\n{}",
                                         gp_quote(p.png), p.script);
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
  views_bars(t, out, plots);
  per_instance_curves(t, results_dir, out, plots);
  return draw(plots, pd, out);
}

}  // namespace vp::report
