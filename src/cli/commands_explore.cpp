// Exploration verbs (Tamassia et al.): explore (one run, or the Fig. 5 sweep of
// strategies x robot counts), tune-utility (NLopt), render-map (Fig. 6/7).
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"
#include "explore/explorer.hpp"
#include "explore/offline.hpp"
#include "explore/tune.hpp"
#include "mesh/scenes.hpp"
#include "report/render.hpp"
#include "report/report.hpp"

namespace vp::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What a run was made from, so render-map can rebuild the same scene.
json source_spec(const ExploreArgs& a) {
  if (!a.scene.empty() || a.source.empty())
    return {{"kind", "scene"},
            {"scene", a.scene.empty() ? "city" : a.scene},
            {"detail", a.detail},
            {"seed", a.scene_seed},
            {"density", a.density}};
  std::string ext = fs::path(a.source).extension().string();
  return {{"kind", ext == ".txt" || ext == ".bal" ? "bal" : "points"}, {"path", fs::absolute(a.source).string()}};
}

ExploreScene load_scene(const json& spec, const ExploreSettings& s, bool quiet) {
  PointCloud pc;
  PrepareOptions po;
  std::optional<TriMesh> mesh;
  po.voxel = s.voxel_m / s.metres_per_unit;
  std::string kind = spec.value("kind", "");
  if (kind == "scene") {
    mesh = make_scene(spec["scene"].get<std::string>(),
                      SceneParams{spec["detail"].get<double>(), spec["seed"].get<std::uint64_t>()});
    pc = sample_facades(*mesh, spec["density"].get<double>(), spec["seed"].get<std::uint64_t>(),
                        "scene:" + spec["scene"].get<std::string>());
    po.align = false;  // already z-up
    po.clip_percent = 0;
  } else if (kind == "bal") {
    pc = read_bal(spec["path"].get<std::string>());
  } else if (kind == "points") {
    pc = read_point_file(spec["path"].get<std::string>());
  } else {
    throw InputError("", "source", "unknown source kind \"" + kind + "\"");
  }
  PrepareReport rep = prepare_cloud(pc, po);
  if (!quiet)
    fmt::print(stderr,
               "explore: {}: {} points in, {} clipped, {} sparse dropped, {} kept; normals {} estimated, {} "
               "visible from everywhere{}\n",
               pc.source, rep.input, rep.clipped, rep.sparse_dropped, rep.kept, rep.normals_estimated,
               rep.normals_unreliable, rep.flipped_up ? "; up axis flipped to match the cameras" : "");
  return ExploreScene(std::move(pc), rep, s, mesh ? &*mesh : nullptr);
}

ExploreSettings settings_from(const ExploreArgs& a) {
  ExploreSettings s;
  if (a.metres_per_unit <= 0) throw InputError("", "--metres-per-unit", "must be > 0");
  if (a.budget <= 0) throw InputError("", "--budget", "must be > 0");
  s.metres_per_unit = a.metres_per_unit;
  s.budget_m = a.budget;
  s.voxel_m = a.voxel;
  s.seed = a.seed;
  s.start = a.start;
  s.claim_whole_voxels = a.coordination == "voxel";
  if (!a.utility.empty()) {
    json u = parse_json(read_file(a.utility), a.utility);
    for (const char* k : {"A", "B", "C"})
      if (!u.contains(k) || !u[k].is_number() || !(u[k].get<double>() > 0))
        throw InputError(a.utility, k, std::string("expected a positive number \"") + k + "\" (vpbench tune-utility)");
    s.A = u["A"];
    s.B = u["B"];
    s.C = u["C"];
  }
  if (a.A > 0) s.A = a.A;
  if (a.B > 0) s.B = a.B;
  if (a.C > 0) s.C = a.C;
  return s;
}

std::vector<int> robot_counts(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    long v = std::strtol(part.c_str(), &end, 10);
    if (end == part.c_str() || *end || v < 1 || v > 100)
      throw InputError("", "--robots", "\"" + text + "\" is not a list of counts in [1, 100]");
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) throw InputError("", "--robots", "empty");
  return out;
}

}  // namespace

int explore_cmd(const ExploreArgs& a) {
  if (!a.source.empty() && !a.scene.empty()) throw InputError("", "--scene", "give a point file or --scene, not both");
  ExploreSettings s = settings_from(a);
  std::vector<int> counts = robot_counts(a.robots);
  std::vector<Strategy> strategies;
  if (a.strategy == "all")
    strategies = {Strategy::Coordinated, Strategy::Uncoordinated, Strategy::SemiRandom, Strategy::Random,
                  Strategy::Offline};
  else
    strategies = {parse_strategy(a.strategy)};
  json spec = source_spec(a);
  ExploreScene scene = load_scene(spec, s, a.quiet);
  const bool sweep = counts.size() > 1 || strategies.size() > 1;
  if (sweep) fs::create_directories(a.output);
  json records = json::array();
  std::vector<std::pair<std::string, ExploreResult>> runs;
  for (Strategy st : strategies)
    for (int k : counts) {
      auto t0 = std::chrono::steady_clock::now();
      OfflineReport off;
      ExploreResult r =
          st == Strategy::Offline ? offline_plan(scene, s, k, "greedy", 8.0, &off) : explore(scene, s, st, k);
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      json j = result_json(scene, s, r);
      j["source_spec"] = spec;
      if (st == Strategy::Offline)
        j["offline"] = {{"candidates", off.candidates},
                        {"nonzeros", off.nonzeros},
                        {"selected", off.selected},
                        {"solver", off.solver},
                        {"lattice_m", 8.0}};
      std::string file = sweep ? (fs::path(a.output) / fmt::format("{}-{}.json", to_string(st), k)).string() : a.output;
      write_file_atomic(file, [&](std::ostream& o) { o << j.dump(1) << '\n'; });
      if (!a.quiet)
        fmt::print(
            stderr, "explore: {} x{}: observed {:.4f} of {} points within {} m per robot; {} stops; {:.2f} s -> {}\n",
            to_string(st), k, r.observed_fraction, scene.cloud.points.size(), s.budget_m,
            [&] {
              std::size_t n = 0;
              for (const auto& rr : r.robots) n += rr.stops.size();
              return n;
            }(),
            secs, file);
      records.push_back({{"format", "vpbench-explore-record/1"},
                         {"source", scene.source},
                         {"strategy", to_string(st)},
                         {"robots", k},
                         {"coordination", s.claim_whole_voxels ? "voxel" : "bin"},
                         {"seed", s.seed},
                         {"budget_m", s.budget_m},
                         {"observed_fraction", r.observed_fraction},
                         {"file", fs::path(file).filename().string()}});
      runs.push_back({fmt::format("{}-{}", to_string(st), k), std::move(r)});
    }
  if (!sweep) return kExitOk;
  const fs::path d(a.output);
  write_file_atomic((d / "fig5.jsonl").string(), [&](std::ostream& o) {
    for (const auto& r : records) o << r.dump() << '\n';
  });
  write_file_atomic((d / "fig5.csv").string(), [&](std::ostream& o) {
    o << "strategy,robots,observed_fraction\n";
    for (const auto& r : records)
      o << fmt::format("{},{},{}\n", r["strategy"].get<std::string>(), r["robots"].get<int>(),
                       r["observed_fraction"].get<double>());
  });
  // Curves of every run, and the Fig. 5 summary, through gnuplot.
  std::string dat, plot_curves, plot_fig5, fig5dat;
  int idx = 0;
  for (const auto& [name, r] : runs) {
    dat += "# " + name + "\n";
    for (const auto& [dist, f] : r.curve) dat += fmt::format("{} {}\n", dist, f);
    dat += "\n\n";
    plot_curves += fmt::format("{}'curves.dat' index {} with steps title '{}'", idx ? ", " : "", idx, name);
    ++idx;
  }
  idx = 0;
  for (Strategy st : strategies) {
    fig5dat += "# " + to_string(st) + "\n";
    for (const auto& r : records)
      if (r["strategy"] == to_string(st))
        fig5dat += fmt::format("{} {}\n", r["robots"].get<int>(), r["observed_fraction"].get<double>());
    fig5dat += "\n\n";
    plot_fig5 +=
        fmt::format("{}'fig5.dat' index {} with linespoints lw 2 title '{}'", idx ? ", " : "", idx, to_string(st));
    ++idx;
  }
  write_file_atomic((d / "curves.dat").string(), [&](std::ostream& o) { o << dat; });
  write_file_atomic((d / "fig5.dat").string(), [&](std::ostream& o) { o << fig5dat; });
  write_file_atomic((d / "plots.gp").string(), [&](std::ostream& o) {
    o << "set terminal pngcairo size 1000,600 noenhanced\nset grid\nset key outside right\n"
      << "set output 'curves.png'\nset xlabel 'distance travelled per robot (m)'\nset ylabel 'fraction of points "
         "observed'\n"
      << "set title 'Observed points versus distance: " << scene.source << "'\nplot " << plot_curves << "\n"
      << "set output 'fig5.png'\nset xlabel 'robots'\nset ylabel 'fraction observed within " << s.budget_m << " m'\n"
      << "set xtics 1\nset title 'Tamassia Fig. 5: " << scene.source << "'\nplot " << plot_fig5 << "\n";
  });
  if (!a.no_plot) {
    const int rc = run_gnuplot("plots.gp", d.string());
    if (rc != 0)
      fmt::print(stderr, "explore: warning: gnuplot {} (plots.gp kept)\n", rc == 127 ? "not found" : "failed");
  }
  if (!a.quiet) fmt::print(stderr, "explore: fig5.csv, fig5.jsonl, curves.png, fig5.png in {}\n", a.output);
  return kExitOk;
}

int tune_utility_cmd(const ExploreArgs& a) {
  ExploreSettings s = settings_from(a);
  if (robot_counts(a.robots) != std::vector<int>{1})
    throw InputError("", "--robots", "the tuning phase runs one robot (Tamassia §V-B)");
  json spec = source_spec(a);
  ExploreScene scene = load_scene(spec, s, a.quiet);
  TuneOptions to;
  to.max_evaluations = a.max_evals;
  to.verbose = !a.quiet;
  json r = tune_utility(scene, s, to);
  r["source_spec"] = spec;
  write_file_atomic(a.output, [&](std::ostream& o) { o << r.dump(2) << '\n'; });
  if (!a.quiet)
    fmt::print(stderr, "tune-utility: A={:.4g} B={:.4g} C={:.4g}: observed {:.4f} after {} runs -> {}\n",
               r["A"].get<double>(), r["B"].get<double>(), r["C"].get<double>(), r["observed_fraction"].get<double>(),
               r["evaluations"].get<int>(), a.output);
  return kExitOk;
}

int render_map_cmd(const RenderMapArgs& a) {
  check_picture_path(a.output);
  std::vector<ExploreResult> runs;
  std::optional<ExploreScene> scene;
  double metres_per_unit = 1;
  for (const auto& path : a.runs) {
    json j = parse_json(read_file(path), path);
    if (j.value("format", "") != "vpbench-explore/1") throw InputError(path, "format", "not a vpbench-explore/1 file");
    ExploreSettings s;
    const json& st = j["settings"];
    s.metres_per_unit = st["metres_per_unit"];
    s.voxel_m = st["voxel_m"];
    s.map_cell_m = st["map_cell_m"];
    s.robot_radius_m = st["robot_radius_m"];
    s.obstacle_low_m = st["obstacle_low_m"];
    s.obstacle_high_m = st["obstacle_high_m"];
    s.camera.near = st["near_m"];
    s.camera.far = st["far_m"];
    s.camera.occluder_points = st["occluder_points"];
    if (!scene) {
      scene.emplace(load_scene(j["source_spec"], s, true));
      metres_per_unit = s.metres_per_unit;
    }
    ExploreResult r;
    for (const auto& rb : j["per_robot"]) {
      RobotRun rr;
      for (const auto& p : rb["path"]) rr.path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      r.robots.push_back(std::move(rr));
    }
    for (const auto& i : j["observed_points"]) {
      auto v = i.get<std::uint32_t>();
      if (v >= scene->cloud.points.size()) throw InputError(path, "observed_points", "point id out of range");
      r.observed.push_back(v);
    }
    runs.push_back(std::move(r));
  }
  render_map_png(*scene, runs, a.output, a.width, metres_per_unit);
  fmt::print(stderr, "render-map: {} run(s) -> {}\n", runs.size(), a.output);
  return kExitOk;
}

}  // namespace vp::cli
