// Verbs of the second half of the data flow: solver listing, solving (with
// verification), and the end-to-end demo.
#include <fmt/format.h>

#include <system_error>
#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "solution/verify.hpp"
#include "solvers/solver.hpp"
#include "visibility/extract.hpp"

namespace vp::cli {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_sigint(int) { g_stop.store(true); }

std::string caps_text(const Capabilities& c) {
  std::string s;
  auto add = [&](bool on, const char* name) {
    if (on) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(c.proves_optimality, "proves optimality");
  add(c.lower_bound, "lower bound");
  add(c.anytime, "anytime");
  add(c.stochastic, "stochastic");
  add(c.reduces, "exact reductions");
  add(c.learns, "learns (model files, learning curve)");
  return s.empty() ? "constructive" : s;
}
// Fault injection for the campaign isolation tests (docs/reliability.md):
// VPBENCH_FAULT=crash:SOLVER or hang:SOLVER makes `solve` with that solver die
// by SIGABRT or never return, and invalid:SOLVER makes it write an answer one
// view short of what it claims, the way a buggy solver would, so the tests
// exercise real process failures rather than simulated records.
void inject_fault(const std::string& solver) {
  const char* env = std::getenv("VPBENCH_FAULT");
  if (!env) return;
  std::string f(env);
  if (f == "crash:" + solver) std::abort();  // SIGABRT: sanitizer builds intercept SIGSEGV, not this
  if (f == "hang:" + solver) {
    std::signal(SIGINT, SIG_IGN);
    for (;;) ::pause();
  }
}
}  // namespace

int solvers(bool json) {
  if (json) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& e : solver_registry()) {
      nlohmann::json ps = nlohmann::json::array();
      for (const auto& p : e.info.params)
        ps.push_back({{"name", p.name},
                      {"type", to_string(p.type)},
                      {"default", p.default_value},
                      {"min", p.min},
                      {"max", p.max},
                      {"help", p.help}});
      arr.push_back({{"name", e.info.name},
                     {"summary", e.info.summary},
                     {"citation", e.info.citation},
                     {"params", ps},
                     {"capabilities",
                      {{"proves_optimality", e.info.caps.proves_optimality},
                       {"lower_bound", e.info.caps.lower_bound},
                       {"anytime", e.info.caps.anytime},
                       {"stochastic", e.info.caps.stochastic},
                       {"reduces", e.info.caps.reduces},
                       {"learns", e.info.caps.learns}}}});
    }
    fmt::print("{}\n", arr.dump(2));
    return kExitOk;
  }
  for (const auto& e : solver_registry()) {
    fmt::print("{}\n  {}\n  source: {}\n  capabilities: {}\n", e.info.name, e.info.summary, e.info.citation,
               caps_text(e.info.caps));
    for (const auto& p : e.info.params) {
      std::string range = (p.type == ParamType::Int || p.type == ParamType::Real || p.type == ParamType::RealList)
                              ? fmt::format(" in [{}, {}]", p.min, p.max)
                              : "";
      fmt::print("  --param {}=<{}>  default {}{}: {}\n", p.name, to_string(p.type), p.default_value, range, p.help);
    }
    fmt::print("\n");
  }
  return kExitOk;
}

namespace {
// The solver's file parameters (FileRole), before any work: an output path
// must be writable, an input file must exist.
void check_file_params(const SolverInfo& info, const ParamSet& params) {
  for (const ParamSpec& spec : info.params) {
    if (spec.file == FileRole::None) continue;
    const std::string& path = params.get_string(spec.name);
    if (path.empty()) continue;
    if (spec.file == FileRole::Output)
      check_output_path(path);
    else if (!std::filesystem::is_regular_file(path))
      throw InputError(path, "--param " + spec.name, "no such file");
  }
}
}  // namespace

int solve(const SolveArgs& a) {
  const SolverEntry& entry = find_solver(a.run.solver);
  if (!a.learning_log.empty() && !entry.info.caps.learns)
    throw InputError("", "--learning-log", "solver " + a.run.solver + " has no learning curve (RL agents only)");
  for (const std::string* out : {&a.output, &a.learning_log})
    if (!out->empty()) check_output_path(*out);
  check_file_params(entry.info, ParamSet::parse(entry.info, a.run.params));
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  inject_fault(a.run.solver);
  RunOptions opt;
  static_cast<RunSpec&>(opt) = a.run;
  opt.verbose = !a.quiet;
  opt.stop = &g_stop;
  // Ctrl-C stops the run; the best solution so far is still verified and written.
  auto previous = std::signal(SIGINT, on_sigint);
  Solution sol = run_solver(inst, a.instance, opt);
  std::signal(SIGINT, previous);
  if (const char* env = std::getenv("VPBENCH_FAULT");
      env && std::string(env) == "invalid:" + a.run.solver && !sol.selected.empty())
    sol.selected.pop_back();  // a solver whose answer misses what it claims (fault injection, docs/reliability.md)
  const double seconds = sol.time_s;
  if (a.reproducible) drop_measurements(sol);
  write_solution(sol, a.output);
  if (!a.learning_log.empty()) {
    // Kaba Fig. 6 as a typed log: one CSV row per block of episodes.
    write_file_atomic(a.learning_log, [&](std::ostream& o) {
      o << "episode,mean_views\n";
      for (const auto& p :
           sol.extra.value("learning_curve", nlohmann::json::object()).value("points", nlohmann::json::array()))
        o << p[0].dump() << ',' << p[1].dump() << '\n';
    });
  }
  // The summary is advice: the solution is written, so a stderr that
  // cannot be written (a full device) does not change the exit status.
  if (!a.quiet) try {
      std::string lb = sol.lower_bound ? fmt::format("{}", *sol.lower_bound) : "none";
      fmt::print(stderr, "{}: status {}, {} views, objective {}, coverage {:.6f}, lower bound {}, {:.3f} s -> {}\n",
                 sol.solver, to_string(sol.status), sol.selected.size(), sol.objective, sol.coverage, lb, seconds,
                 a.output);
      for (const AlternativeAnswer& alt : sol.alternatives)
        fmt::print(stderr, "  and {}: {} views, objective {}, coverage {:.6f}, found at {:.3f} s\n", alt.name,
                   alt.selected.size(), alt.objective, alt.coverage, alt.time_s);
      if (sol.extra.contains("verification"))
        for (const auto& p : sol.extra["verification"])
          fmt::print(stderr, "verification failed: {}\n", p.get<std::string>());
    } catch (const std::system_error&) {
    }
  return sol.status == SolveStatus::Error ? kExitFailed : kExitOk;
}

int demo(const DemoArgs& a) {
  namespace fs = std::filesystem;
  fs::create_directories(a.output_dir);
  fmt::print("vpbench demo: scene '{}' -> candidate views -> Embree visibility -> instance -> solvers -> verify\n",
             a.scene);
  TriMesh mesh = make_scene(a.scene);
  std::string views_spec = "sphere:300";
  for (const auto& s : scene_catalogue())
    if (s.name == a.scene) views_spec = s.default_views;
  std::vector<View> views = generate_views(views_spec, mesh);
  Camera cam;
  cam.near = -1;
  resolve_camera_limits(cam, mesh.bounds());
  ExtractStats st;
  Instance inst = extract_instance(mesh, views, cam, ExtractOptions{}, &st);
  inst.name = a.scene;
  inst.meta.insert(inst.meta.begin(), {{"source", "scene:" + a.scene}, {"views", views_spec}});
  std::string path = (fs::path(a.output_dir) / (a.scene + ".vpi")).string();
  write_vpi(inst, path);
  fmt::print("  mesh        {} triangles\n", mesh.num_faces());
  fmt::print("  views       {} candidates ({}), {} kept\n", views.size(), views_spec, inst.num_views());
  fmt::print("  extraction  {} nonzeros, {} rays in {:.3f} s; coverable {:.2f}% of the area\n", inst.nnz(), st.rays,
             st.seconds, 100.0 * inst.coverable_weight() / inst.total_weight());
  fmt::print("  instance    {} (fingerprint {})\n", path, inst.fingerprint());
  fmt::print("\n  {:<20} {:>6} {:>6} {:>10} {:>8} {:>9}  {}\n", "solver", "rcc", "views", "coverage", "bound", "time",
             "verified");
  for (double rcc : {0.99, 1.0})
    for (const auto& e : solver_registry()) {
      RunOptions opt;
      opt.solver = e.info.name;
      opt.rcc = rcc;
      opt.time_limit = a.time_limit;
      Solution sol = run_solver(inst, path, opt);
      Verdict v = verify(inst, sol);
      std::string lb = sol.lower_bound ? fmt::format("{:.0f}", *sol.lower_bound) : "-";
      fmt::print("  {:<20} {:>6} {:>6} {:>10.6f} {:>8} {:>8.3f}s  {} ({})\n", e.info.name, rcc, sol.selected.size(),
                 sol.coverage, lb, sol.time_s, v.ok ? "yes" : "NO", to_string(sol.status));
      write_solution(sol,
                     (fs::path(a.output_dir) / fmt::format("{}-{}-rcc{}.json", a.scene, e.info.name, rcc)).string());
    }
  fmt::print("\nfiles in {}/ ; try: vpbench info {}\n", a.output_dir, path);
  return kExitOk;
}

}  // namespace vp::cli
