// Tour verbs: tour (OMPL paths + visit order for the chosen views) and
// evaluate (coverage versus distance travelled).
#include <fmt/format.h>

#include <filesystem>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "instance/formats.hpp"
#include "report/report.hpp"
#include "solution/solution.hpp"
#include "tours/tour.hpp"

namespace vp::cli {

namespace fs = std::filesystem;
using nlohmann::json;

int tour(const TourArgs& a) {
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  Solution sol = read_solution(a.solution);
  TourSettings s;
  s.planner.space = parse_tour_space(a.space);
  s.planner.planner = a.planner;
  s.planner.safety_radius = a.safety_radius;
  s.planner.roadmap_samples = a.samples;
  s.planner.query_time = a.query_time;
  s.planner.seed = a.seed;
  s.planner.nav.cell = a.cell;
  s.planner.nav.height_limit = a.height_limit;
  s.planner.nav.step = a.step;
  s.robots = a.robots;
  s.closed = a.closed;
  if (a.objective != "minmax" && a.objective != "sum")
    throw InputError("", "--objective", "\"" + a.objective + "\" is not minmax or sum");
  s.objective = a.objective == "sum" ? TourObjective::Sum : TourObjective::MinMax;
  s.start = a.start;
  s.padding = a.padding;
  s.total_time = a.total_time;
  s.verbose = !a.quiet;
  TourPlan plan = plan_tours(inst, sol, fs::absolute(a.instance).string(), fs::absolute(a.solution).string(), s);
  json summary = evaluate_tour(inst, to_json(plan, nullptr), EvalOptions{}).summary;
  const double planning_s = plan.planning_s;
  if (a.reproducible) plan.planning_s = 0;
  write_tour(plan, summary, a.output);
  if (!a.quiet) {
    fmt::print(stderr,
               "tour: {} views, {} robot(s), total length {:.3f}, longest {:.3f} (nearest neighbour alone {:.3f}); "
               "{} queries: {} straight, {} planned, {} via the start; {:.2f} s -> {}\n",
               summary["views"].get<std::size_t>(), plan.tours.size(), plan.total_length, plan.max_length,
               plan.nn_length, plan.queries, plan.straight, plan.planned, plan.via_start, planning_s, a.output);
    for (ViewId v : plan.unreachable)
      fmt::print(stderr, "tour: view {} is unreachable (no collision-free path)\n", v.value());
  }
  return kExitOk;
}

int evaluate(const EvaluateArgs& a) {
  json t = read_tour(a.tour);
  std::string inst_path = a.instance.empty() ? t["instance"].get<std::string>() : a.instance;
  Instance inst = read_instance(inst_path);
  if (a.speed <= 0) throw InputError("", "--speed", "must be > 0");
  if (a.metres_per_unit <= 0) throw InputError("", "--metres-per-unit", "must be > 0");
  Evaluation ev = evaluate_tour(inst, t, EvalOptions{a.speed, a.dwell, a.budget, a.metres_per_unit}, a.tour);
  fmt::print("{}\n", ev.summary.dump(2));
  if (a.output_dir.empty()) return kExitOk;
  fs::create_directories(a.output_dir);
  const fs::path d(a.output_dir);
  write_file_atomic((d / "curve.csv").string(), [&](std::ostream& o) {
    o << "distance,distance_m,total_distance,time_s,robot,view,coverage\n";
    for (const auto& p : ev.curve)
      o << fmt::format("{},{},{},{},{},{},{}\n", p.distance, p.distance * a.metres_per_unit, p.total_distance, p.time_s,
                       p.robot, p.view, p.coverage);
  });
  write_file_atomic((d / "summary.json").string(), [&](std::ostream& o) { o << ev.summary.dump(2) << '\n'; });
  if (!a.no_plot) {
    write_file_atomic((d / "curve.gp").string(), [&](std::ostream& o) {
      o << "set terminal pngcairo size 900,600 noenhanced\nset output 'curve.png'\nset grid\nset datafile separator "
           "','\n"
        << "set xlabel 'distance travelled per robot (m)'\nset ylabel 'covered fraction of the coverable area'\n"
        << "set yrange [0:1.02]\nset key bottom right\n"
        << fmt::format("set title 'Coverage versus distance: {} ({} robot(s))'\n", t.value("solver", "?"),
                       t["tours"].size())
        << "plot 'curve.csv' using 2:7 skip 1 with steps lw 2 title 'coverage'\n";
    });
    const int rc = run_gnuplot("curve.gp", d.string());
    if (rc != 0)
      fmt::print(stderr, "evaluate: warning: gnuplot {} (curve.gp kept; Debian package gnuplot-nox)\n",
                 rc == 127 ? "not found" : "failed");
  }
  fmt::print(stderr, "evaluate: curve.csv, summary.json{} in {}\n", a.no_plot ? "" : ", curve.png", a.output_dir);
  return kExitOk;
}

}  // namespace vp::cli
