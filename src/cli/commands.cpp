// Verbs of the first half of the data flow: scenes, extraction, instance
// inspection and conversion, verification.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "report/render.hpp"
#include "solution/verify.hpp"
#include "tours/tour.hpp"
#include "visibility/build.hpp"

namespace vp::cli {

int scene(const SceneArgs& a) {
  TriMesh m = make_scene(a.name, SceneParams{a.detail, a.seed});
  write_mesh(m, a.output, a.ascii);
  fmt::print(stderr, "scene {}: {} vertices, {} triangles -> {}\n", a.name, m.vertices.size(), m.triangles.size(), a.output);
  return kExitOk;
}

int scenes() {
  for (const auto& s : scene_catalogue()) fmt::print("{:<8} {}  (default views {})\n", s.name, s.description, s.default_views);
  return kExitOk;
}

int extract(const ExtractArgs& a) {
  ExtractSpec spec;
  spec.mesh = a.mesh;
  spec.scene = a.scene;
  spec.detail = a.detail;
  spec.scene_seed = a.scene_seed;
  spec.views = a.views;
  spec.camera = a.camera;
  spec.options.mode = parse_sampling_mode(a.sampling);
  spec.options.samples = a.samples;
  spec.options.min_fraction = a.min_fraction;
  spec.options.min_hits = a.min_hits;
  spec.options.min_clearance = a.min_clearance;
  spec.options.drop_inside = !a.keep_inside;
  spec.options.threads = a.threads;
  if (!a.quiet) fmt::print(stderr, "extract: {} ...\n", !a.scene.empty() ? "scene " + a.scene : a.mesh);
  BuildReport rep;
  Instance inst = build_instance(spec, &rep);
  write_vpi(inst, a.output);
  if (!a.quiet) {
    const ExtractStats& st = rep.extract;
    if (!a.mesh.empty())
      fmt::print(stderr, "mesh: {} faces, {} degenerate dropped, {} boundary edges, {} non-manifold edges\n",
                 rep.mesh_faces, rep.mesh.degenerate_dropped, rep.mesh.boundary_edges, rep.mesh.nonmanifold_edges);
    fmt::print(stderr, "views: {} candidates ({}), {} kept, {} inside the solid, {} too close to the surface\n",
               rep.candidate_views, rep.views_spec, inst.num_views(), st.dropped_inside, st.dropped_close);
    fmt::print(stderr, "visibility: {} faces, {} nonzeros, {} rays, {:.3f} s ({:.0f} views/s); coverable {:.2f}% of the area\n",
               rep.mesh_faces, inst.nnz(), st.rays, st.seconds, inst.num_views() / std::max(st.seconds, 1e-9),
               100.0 * inst.coverable_weight() / std::max(inst.total_weight(), 1e-300));
    fmt::print(stderr, "wrote {} (fingerprint {})\n", a.output, inst.fingerprint());
  }
  return kExitOk;
}

int info(const InfoArgs& a) {
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  std::size_t mn = SIZE_MAX, mx = 0;
  double area_mn = 1e300, area_mx = 0, area_sum = 0;
  std::size_t empty_views = 0;
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    auto fs = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    mn = std::min(mn, fs.size());
    mx = std::max(mx, fs.size());
    double area = 0;
    for (FaceId f : fs) area += inst.face_weight[f.index()];
    area_mn = std::min(area_mn, area);
    area_mx = std::max(area_mx, area);
    area_sum += area;
    if (fs.empty()) ++empty_views;
  }
  std::size_t boundary = 0, interior = 0, nonmanifold = 0;
  for (std::size_t e = 0; e < inst.num_edges(); ++e) {
    auto d = inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e))).size();
    (d == 1 ? boundary : d == 2 ? interior : nonmanifold)++;
  }
  const double n = static_cast<double>(std::max<std::size_t>(inst.num_views(), 1));
  bool unit_costs = std::all_of(inst.view_cost.begin(), inst.view_cost.end(), [](double c) { return c == 1.0; });
  if (a.json) {
    nlohmann::json j;
    j["name"] = inst.name;
    j["fingerprint"] = inst.fingerprint();
    j["views"] = inst.num_views();
    j["faces"] = inst.num_faces();
    j["nnz"] = inst.nnz();
    j["edges"] = {{"total", inst.num_edges()}, {"boundary", boundary}, {"interior", interior}, {"nonmanifold", nonmanifold}};
    j["total_weight"] = inst.total_weight();
    j["coverable_weight"] = inst.coverable_weight();
    j["coverable_faces"] = inst.num_coverable();
    j["unit_costs"] = unit_costs;
    j["faces_per_view"] = {{"min", mn}, {"mean", inst.nnz() / n}, {"max", mx}};
    j["weight_per_view"] = {{"min", area_mn}, {"mean", area_sum / n}, {"max", area_mx}};
    j["empty_views"] = empty_views;
    j["has_geometry"] = inst.has_geometry();
    nlohmann::json meta = nlohmann::json::object();
    for (const auto& [k, v] : inst.meta) meta[k] = v;
    j["meta"] = meta;
    fmt::print("{}\n", j.dump(2));
    return kExitOk;
  }
  fmt::print("instance      {}\n", inst.name);
  fmt::print("fingerprint   {}\n", inst.fingerprint());
  fmt::print("views         {} ({} costs{})\n", inst.num_views(), unit_costs ? "unit" : "weighted",
             empty_views ? fmt::format(", {} see nothing", empty_views) : "");
  fmt::print("faces         {} ({} coverable, {} seen by no view)\n", inst.num_faces(), inst.num_coverable(),
             inst.num_faces() - inst.num_coverable());
  fmt::print("nonzeros      {} (density {:.3f}%)\n", inst.nnz(),
             100.0 * inst.nnz() / std::max(1.0, n * static_cast<double>(inst.num_faces())));
  fmt::print("total weight  {:.6g}\n", inst.total_weight());
  fmt::print("coverable     {:.6g} ({:.2f}%)\n", inst.coverable_weight(),
             100.0 * inst.coverable_weight() / std::max(inst.total_weight(), 1e-300));
  if (inst.num_edges())
    fmt::print("edges         {} ({} boundary, {} interior, {} non-manifold)\n", inst.num_edges(), boundary, interior,
               nonmanifold);
  else
    fmt::print("edges         none (no adjacency: lambda-greedy boundary length is 0)\n");
  fmt::print("faces/view    min {} mean {:.1f} max {}\n", mn, inst.nnz() / n, mx);
  fmt::print("weight/view   min {:.6g} mean {:.6g} max {:.6g}\n", area_mn, area_sum / n, area_mx);
  if (inst.camera)
    fmt::print("camera        hfov {} vfov {} near {:.4g} far {:.4g} incidence {}\n", inst.camera->hfov_deg,
               inst.camera->vfov_deg, inst.camera->near, inst.camera->far, inst.camera->incidence_deg);
  for (const auto& [k, v] : inst.meta) fmt::print("meta          {} = {}\n", k, v);
  return kExitOk;
}

int convert(const ConvertArgs& a) {
  Instance inst = read_instance(a.input, parse_instance_format(a.from));
  if (a.to == "vpi") {
    write_vpi(inst, a.output);
  } else {
    for (const auto& w : write_orlib_scp(inst, a.output)) fmt::print(stderr, "convert: warning: {}\n", w);
  }
  fmt::print(stderr, "convert: {} -> {} ({} views, {} faces, {} nonzeros)\n", a.input, a.output, inst.num_views(),
             inst.num_faces(), inst.nnz());
  return kExitOk;
}

int render(const RenderArgs& a) {
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  Solution sol = read_solution(a.solution);
  if (sol.instance_fingerprint != inst.fingerprint())
    throw InputError(a.solution, "field \"instance_fingerprint\"", "solution belongs to another instance");
  RenderOptions opt;
  opt.width = a.width;
  opt.height = a.height;
  opt.overlap = a.overlap;
  opt.draw_cameras = !a.no_cameras;
  if (!a.eye.empty()) {
    std::vector<View> v = parse_views(a.eye + "\n", false, "--eye");
    opt.eye = v.at(0);
  }
  if (!a.tour.empty()) {
    nlohmann::json t = read_tour(a.tour);
    if (t["instance_fingerprint"] != inst.fingerprint())
      throw InputError(a.tour, "field \"instance_fingerprint\"", "the tour belongs to another instance");
    for (const auto& r : t["tours"]) {
      std::vector<Vec3> path;
      for (const auto& p : r.value("path", nlohmann::json::array()))
        if (p.is_array() && p.size() == 3) path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      opt.paths.push_back(std::move(path));
    }
  }
  write_png(render_coverage(inst, sol, opt), a.output);
  if (!a.ply.empty()) write_coverage_ply(inst, sol, a.ply, a.overlap);
  fmt::print(stderr, "render: {} views of {} -> {}{}\n", sol.selected.size(), inst.name, a.output,
             a.ply.empty() ? "" : " and " + a.ply);
  return kExitOk;
}

int verify(const VerifyArgs& a) {
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  Solution sol = read_solution(a.solution);
  Verdict v = verify(inst, sol);
  if (!a.quiet) {
    if (v.ok) {
      fmt::print("OK: {} views, objective {}, coverage {:.6f} (rcc {}), solver {}\n", sol.selected.size(), v.objective,
                 v.coverage, sol.rcc, sol.solver);
      if (sol.lower_bound) fmt::print("    lower bound {}: {}\n", *sol.lower_bound, v.bound_note);
    } else
      for (const auto& p : v.problems) fmt::print("FAIL: {}: {}\n", a.solution, p);
  }
  return v.ok ? kExitOk : kExitFailed;
}

}  // namespace vp::cli
