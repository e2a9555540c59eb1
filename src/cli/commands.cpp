// Verbs of the first half of the data flow: scenes, extraction, instance
// inspection and conversion, verification.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"
#include "core/status_line.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "report/render.hpp"
#include "solution/verify.hpp"
#include "solvers/model_export.hpp"
#include "solvers/reduce.hpp"
#include "solvers/solvers.hpp"
#include "tours/tour.hpp"
#include "visibility/build.hpp"

namespace vp::cli {

int scene(const SceneArgs& a) {
  TriMesh m = make_scene(a.name, SceneParams{a.detail, a.seed});
  const Eigen::Matrix3d turn = up_rotation(a.up, "--up");
  for (Vec3& v : m.vertices) v = turn * v;
  write_mesh(m, a.output, a.ascii);
  fmt::print(stderr, "scene {}: {} vertices, {} triangles -> {}\n", a.name, m.vertices.size(), m.triangles.size(),
             a.output);
  return kExitOk;
}

int scenes() {
  for (const auto& s : scene_catalogue())
    fmt::print("{:<8} {}  (default views {})\n", s.name, s.description, s.default_views);
  return kExitOk;
}

namespace {
// The format an output name implies ("" when its extension implies none).
std::string format_of_extension(const std::string& path) {
  std::filesystem::path p(path);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".gz") return format_of_extension(p.stem().string()) == "vpb" ? "vpb" : "";
  if (ext == ".vpi") return "vpi";
  if (ext == ".vpb") return "vpb";
  if (ext == ".scp") return "orlib";
  if (ext == ".mps") return "mps";
  if (ext == ".lp") return "lp";
  return "";
}
}  // namespace

namespace {
// The flags that make `vpbench extract` repeat this extraction (every
// setting spelled out, so a job does not depend on the defaults of the
// binary that runs it).
std::string extract_command_line(const ExtractArgs& a) {
  std::string cmd = " extract";
  auto word = [&](const char* flag, const std::string& v) {
    if (!v.empty()) cmd += fmt::format(" {}{}", flag, shell_word(v));
  };
  word("", a.mesh.empty() ? "" : std::filesystem::absolute(a.mesh).string());
  word("--scene ", a.scene);
  cmd += fmt::format(" --detail {} --scene-seed {}", a.detail, a.scene_seed);
  word("--views ", a.views);
  word("--up ", a.up);
  word("--camera ", a.camera);
  cmd += fmt::format(" --sampling {} --samples {} --min-fraction {} --min-hits {}", shell_word(a.sampling), a.samples,
                     a.min_fraction, a.min_hits);
  if (a.min_clearance >= 0) cmd += fmt::format(" --min-clearance {}", a.min_clearance);
  if (a.keep_inside) cmd += " --keep-inside";
  return cmd + fmt::format(" -j {}", a.threads);
}

// OUT.vpb -> the absolute OUT without its extension; its shards are
// OUT.shard-I-of-N.vpb beside it.
std::string shard_stem(const std::string& output) {
  std::string stem = std::filesystem::absolute(output).string();
  for (const char* ext : {".gz", ".vpb", ".vpi"})
    if (stem.ends_with(ext)) stem.resize(stem.size() - std::strlen(ext));
  return stem;
}
std::string shard_path(const std::string& output, std::size_t i, std::size_t n) {
  return fmt::format("{}.shard-{}-of-{}.vpb", shard_stem(output), i, n);
}

// --shards N with --emit-jobs / --emit-slurm: the N shard extractions as
// job lines (GNU parallel) or a Slurm array, and the join that follows.
int emit_extract_jobs(const ExtractArgs& a) {
  if (a.shards < 1) throw InputError("", "", "--emit-jobs / --emit-slurm need --shards N (N >= 1)");
  const std::string self = self_exe(), out = std::filesystem::absolute(a.output).string();
  refuse_control_characters({&self, &out, &a.emit_jobs, &a.emit_slurm, &a.mesh, &a.views, &a.camera});
  const std::string cmd = shell_word(self) + extract_command_line(a);
  std::string join = fmt::format("{} join", shell_word(self));
  for (std::size_t i = 0; i < a.shards; ++i) join += fmt::format(" {}", shell_word(shard_path(a.output, i, a.shards)));
  join += fmt::format(" -o {}", shell_word(out));
  if (!a.emit_jobs.empty())
    write_file_atomic(a.emit_jobs, [&](std::ostream& o) {
      for (std::size_t i = 0; i < a.shards; ++i)
        o << cmd << " --shard " << i << "/" << a.shards << " -o " << shell_word(shard_path(a.output, i, a.shards))
          << " -q\n";
    });
  if (!a.emit_slurm.empty()) {
    write_file_atomic(a.emit_slurm, [&](std::ostream& o) {
      o << "#!/bin/bash\n# vpbench extraction in " << a.shards << " shards as a Slurm job array. Submit with: sbatch "
        << shell_word(a.emit_slurm) << "\n# then: " << join
        << "\n#SBATCH --job-name=vpbench-extract\n#SBATCH --array=0-" << a.shards - 1
        << "\n#SBATCH --cpus-per-task=2\n#SBATCH --output=" << shell_word(shard_stem(a.output) + ".slurm-%A_%a.out")
        << "\nset -euo pipefail\nSTEM=" << shell_word(shard_stem(a.output)) << "\nI=$SLURM_ARRAY_TASK_ID\nexec " << cmd
        << " --shard \"$I/" << a.shards << "\" -o \"$STEM.shard-$I-of-" << a.shards << ".vpb\" -q\n";
    });
    std::filesystem::permissions(a.emit_slurm, std::filesystem::perms::owner_exec, std::filesystem::perm_options::add);
  }
  if (!a.quiet)
    fmt::print(stderr, "extract: wrote {} shard job(s){}{}; afterwards: {}\n", a.shards,
               a.emit_jobs.empty() ? "" : " to " + a.emit_jobs,
               a.emit_slurm.empty() ? "" : " and the Slurm array " + a.emit_slurm, join);
  return kExitOk;
}
}  // namespace

int extract(const ExtractArgs& a) {
  if (!a.emit_jobs.empty() || !a.emit_slurm.empty()) return emit_extract_jobs(a);
  if (a.shards != 0)
    throw InputError("", "", "--shards N goes with --emit-jobs / --emit-slurm; one shard is --shard I/N");
  const auto [shard, shards] =
      a.shard.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parse_shard(a.shard, "--shard");
  const ExtractSpec spec{.mesh = a.mesh,
                         .scene = a.scene,
                         .detail = a.detail,
                         .scene_seed = a.scene_seed,
                         .views = a.views,
                         .up = a.up,
                         .camera = a.camera,
                         .options = {.mode = parse_sampling_mode(a.sampling),
                                     .samples = a.samples,
                                     .min_fraction = a.min_fraction,
                                     .min_hits = a.min_hits,
                                     .min_clearance = a.min_clearance,
                                     .threads = a.threads,
                                     .drop_inside = !a.keep_inside},
                         .shard = shard,
                         .shards = shards};
  const std::string format = format_of_extension(a.output);
  if (format != "" && format != "vpi" && format != "vpb")
    throw InputError(a.output, "",
                     fmt::format("extract writes .vpi (text) or .vpb (binary) instances, not {}: extract, then "
                                 "`vpbench convert`",
                                 format));
  check_output_path(a.output);
  if (!a.quiet) fmt::print(stderr, "extract: {} ...\n", !a.scene.empty() ? "scene " + a.scene : a.mesh);
  StatusLine status(!a.quiet);
  ExtractHooks hooks;
  // The binary writer holds the encoded file (LEB128 gaps: docs/performance.md).
  hooks.output_bytes_per_nonzero = format == "vpb" ? kVpbBytesPerNonzero : 0.0;
  hooks.estimate = [&](const ExtractEstimate& e) {
    if (a.quiet) return;
    status.clear();
    fmt::print(stderr,
               "memory: about {:.0f} MB at the peak ({:.3g} nonzeros estimated from {} of {} views; limit {:.0f} MB)\n",
               e.peak_bytes / 1048576.0, e.nonzeros, e.sampled_views, e.views, memory_limit_bytes() / 1048576.0);
  };
  hooks.progress = [&](std::size_t done, std::size_t total) {
    status.update(fmt::format("visibility: {} / {} views", done, total));
  };
  BuildReport rep;
  Instance inst = build_instance(spec, &rep, hooks);
  status.clear();
  if (format == "vpb")
    write_vpb(inst, a.output);
  else
    write_vpi(inst, a.output);
  if (!a.quiet) {
    const ExtractStats& st = rep.extract;
    if (!a.mesh.empty())
      fmt::print(stderr, "mesh: {} faces, {} degenerate dropped, {} boundary edges, {} non-manifold edges\n",
                 rep.mesh_faces, rep.mesh.degenerate_dropped, rep.mesh.boundary_edges, rep.mesh.nonmanifold_edges);
    fmt::print(stderr, "views: {} candidates ({}), {} kept, {} inside the solid, {} too close to the surface\n",
               rep.candidate_views, rep.views_spec, inst.num_views(), st.dropped_inside, st.dropped_close);
    fmt::print(stderr,
               "visibility: {} faces, {} nonzeros, {} rays, {:.3f} s ({:.0f} views/s); coverable {:.2f}% of the area\n",
               rep.mesh_faces, inst.nnz(), st.rays, st.seconds, inst.num_views() / std::max(st.seconds, 1e-9),
               100.0 * inst.coverable_weight() / std::max(inst.total_weight(), 1e-300));
    fmt::print(stderr, "wrote {} (fingerprint {})\n", a.output, inst.fingerprint());
  }
  return kExitOk;
}

int join(const JoinArgs& a) {
  const std::string format = format_of_extension(a.output);
  if (format != "" && format != "vpi" && format != "vpb")
    throw InputError(a.output, "", "join writes .vpi (text) or .vpb (binary) instances");
  check_output_path(a.output);
  std::vector<Instance> parts;
  for (const auto& p : a.parts) parts.push_back(read_instance(p));
  Instance inst = join_shards(std::move(parts), a.parts);
  if (format == "vpb")
    write_vpb(inst, a.output);
  else
    write_vpi(inst, a.output);
  if (!a.quiet)
    fmt::print(stderr, "join: {} parts -> {} ({} views, {} nonzeros, fingerprint {})\n", a.parts.size(), a.output,
               inst.num_views(), inst.nnz(), inst.fingerprint());
  return kExitOk;
}

namespace {
// `info --reductions`: the sizes after each exact reduction, and how many
// views reduced-cost fixing removes against greedy's pruned cover.
nlohmann::json reduction_report(const Instance& inst, double rcc) {
  if (!(rcc > 0 && rcc <= 1)) throw InputError("", "", fmt::format("--rcc {} must be in (0, 1]", rcc));
  const Reduction red = reduce_instance(inst, rcc);
  const ReductionStats& st = red.stats;
  nlohmann::json j = {{"rcc", rcc},
                      {"rows",
                       {{"coverable", st.coverable_faces},
                        {"distinct", st.rows_merged},
                        {"dominated", st.rows_dominated},
                        {"left", red.reduced->num_faces()}}},
                      {"views",
                       {{"total", st.views},
                        {"empty", st.cols_empty},
                        {"dominated", st.cols_dominated},
                        {"left", red.reduced->num_views()}}},
                      {"complete", st.complete},
                      {"seconds", st.seconds}};
  const Instance& work = *red.reduced;
  const double required = required_weight(work.coverable_weight(), rcc);
  CoverState s(work);
  greedy_order(work, required, s);
  remove_redundant(s, required);
  const Termination minute(60.0);
  if (auto lp = lp_bound(work, rcc, minute)) {
    const auto out = excluded_by_reduced_cost(work, rcc, lp->multipliers, s.cost() - (integral_costs(work) ? 1 : 0));
    j["reduced_cost_fixing"] = {{"lp", lp->value}, {"greedy_cost", s.cost()}, {"excluded_views", out.size()}};
  }
  return j;
}

void print_reductions(const nlohmann::json& r) {
  fmt::print("reductions    at rcc {}{}, {:.3f} s:\n", r["rcc"].get<double>(),
             r["complete"].get<bool>() ? "" : " (dominance stopped by its work budget)", r["seconds"].get<double>());
  const auto& rows = r["rows"];
  const auto& views = r["views"];
  fmt::print("  rows        {} coverable -> {} distinct -> {} after {} dominated\n",
             rows["coverable"].get<std::size_t>(), rows["distinct"].get<std::size_t>(), rows["left"].get<std::size_t>(),
             rows["dominated"].get<std::size_t>());
  fmt::print("  views       {} -> {} ({} see no row, {} dominated)\n", views["total"].get<std::size_t>(),
             views["left"].get<std::size_t>(), views["empty"].get<std::size_t>(),
             views["dominated"].get<std::size_t>());
  if (r.contains("reduced_cost_fixing")) {
    const auto& f = r["reduced_cost_fixing"];
    fmt::print("  fixing      LP {:.6g}, greedy's cover {}: {} views in no better cover (LP reduced costs)\n",
               f["lp"].get<double>(), f["greedy_cost"].get<double>(), f["excluded_views"].get<std::size_t>());
  }
}
}  // namespace

int info(const InfoArgs& a) {
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  const nlohmann::json reductions = a.reductions ? reduction_report(inst, a.rcc) : nlohmann::json();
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
    j["edges"] = {
        {"total", inst.num_edges()}, {"boundary", boundary}, {"interior", interior}, {"nonmanifold", nonmanifold}};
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
    if (a.reductions) j["reductions"] = reductions;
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
  if (a.reductions) print_reductions(reductions);
  return kExitOk;
}

int convert(const ConvertArgs& a) {
  const std::string implied = format_of_extension(a.output);
  const std::string to = a.to.empty() ? implied : a.to;
  if (to.empty())
    throw InputError(a.output, "",
                     "no format given: use --to vpi|vpb|orlib|mps|lp or a .vpi .vpb .vpb.gz .scp .mps .lp name");
  if (!implied.empty() && implied != to)
    throw InputError(a.output, "", fmt::format("the extension says {}, --to says {}", implied, to));
  if (a.rcc_given && to != "mps" && to != "lp")
    throw InputError("", "", fmt::format("--rcc applies to the mps and lp models, not to {}", to));
  check_output_path(a.output);
  Instance inst = read_instance(a.input, parse_instance_format(a.from));
  if (to == "vpi") {
    write_vpi(inst, a.output);
  } else if (to == "vpb") {
    write_vpb(inst, a.output);
  } else if (to == "orlib") {
    for (const auto& w : write_orlib_scp(inst, a.output)) fmt::print(stderr, "convert: warning: {}\n", w);
  } else {
    write_cover_model(inst, a.rcc, to == "mps" ? ModelFormat::Mps : ModelFormat::Lp, a.output);
    if (inst.num_coverable() < inst.num_faces())
      fmt::print(stderr, "convert: {} faces seen by no view are not in the model (rcc counts the coverable area)\n",
                 inst.num_faces() - inst.num_coverable());
  }
  fmt::print(stderr, "convert: {} -> {} ({} views, {} faces, {} nonzeros)\n", a.input, a.output, inst.num_views(),
             inst.num_faces(), inst.nnz());
  return kExitOk;
}

int render(const RenderArgs& a) {
  check_picture_path(a.output);
  Instance inst = read_instance(a.instance, parse_instance_format(a.format));
  Solution sol = read_solution(a.solution);
  if (sol.instance_fingerprint != inst.fingerprint())
    throw InputError(a.solution, "field \"instance_fingerprint\"", "solution belongs to another instance");
  RenderOptions opt;
  opt.width = a.width;
  opt.height = a.height;
  opt.overlap = a.overlap;
  opt.draw_cameras = !a.no_cameras;
  opt.caption = !a.no_caption;
  opt.up = a.up.empty() ? up_axis_of(inst.meta_value("views")) : a.up;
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
        if (p.is_array() && p.size() == 3)
          path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      opt.paths.push_back(std::move(path));
    }
  }
  write_picture(render_coverage(inst, sol, opt), a.output);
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
      for (const AlternativeAnswer& alt : sol.alternatives)
        fmt::print("    and {}: {} views, objective {}, coverage {:.6f}\n", alt.name, alt.selected.size(),
                   alt.objective, alt.coverage);
    } else
      for (const auto& p : v.problems) fmt::print("FAIL: {}: {}\n", a.solution, p);
  }
  return v.ok ? kExitOk : kExitFailed;
}

}  // namespace vp::cli
