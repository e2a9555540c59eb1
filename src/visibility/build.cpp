#include "visibility/build.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"
#include "mesh/scenes.hpp"
#include "views/views.hpp"

namespace vp {

namespace {
constexpr const char* kShardKey = "shard";
std::string generator_of(const ExtractSpec& spec) {
  if (!spec.views.empty()) return spec.views;
  for (const auto& s : scene_catalogue())
    if (!spec.scene.empty() && s.name == spec.scene) return s.default_views;
  return "sphere:300";
}
std::string resolved_views(const ExtractSpec& spec) { return with_up_axis(generator_of(spec), spec.up); }
std::string source_name(const ExtractSpec& spec) { return spec.mesh.empty() ? "scene:" + spec.scene : spec.mesh; }
}  // namespace

std::string spec_hash(const ExtractSpec& spec) {
  Fnv1a h;
  h.str("vpbench-extract-spec/1");
  h.str(spec.scene);
  if (!spec.scene.empty()) {
    h.f64(spec.detail);
    h.u64(spec.scene_seed);
  } else {
    h.str(hash_hex(read_file(spec.mesh)));
  }
  h.str(resolved_views(spec));
  h.str(spec.camera);
  h.str(to_string(spec.options.mode));
  h.u64(static_cast<std::uint64_t>(spec.options.samples));
  h.f64(spec.options.min_fraction);
  h.u64(static_cast<std::uint64_t>(spec.options.min_hits));
  h.f64(spec.options.min_clearance);
  h.u64(spec.options.drop_inside ? 1 : 0);
  h.str(spec.name);
  return h.hex();
}

Instance build_instance(const ExtractSpec& spec, BuildReport* report, const ExtractHooks& hooks) {
  if (spec.mesh.empty() == spec.scene.empty())
    throw InputError("", "", "extraction needs exactly one of a mesh file or a scene name");
  BuildReport local;
  BuildReport& rep = report ? *report : local;
  TriMesh mesh;
  std::string source, mesh_hash;
  if (!spec.scene.empty()) {
    mesh = make_scene(spec.scene, SceneParams{spec.detail, spec.scene_seed});
    source = fmt::format("scene:{} detail={} seed={}", spec.scene, spec.detail, spec.scene_seed);
    mesh_hash = "procedural";
  } else {
    mesh = load_mesh(spec.mesh, &rep.mesh);
    source = spec.mesh;
    mesh_hash = hash_hex(read_file(spec.mesh));
  }
  rep.views_spec = resolved_views(spec);
  Camera cam;
  cam.near = -1;  // automatic unless given
  cam.far = 0;
  if (!spec.camera.empty()) cam = parse_camera(spec.camera, cam);
  resolve_camera_limits(cam, mesh.bounds());
  cam.validate("camera");
  std::vector<View> views = generate_views(rep.views_spec, mesh);
  const std::size_t all_views = views.size();
  const std::size_t lo = spec.shard * all_views / spec.shards, hi = (spec.shard + 1) * all_views / spec.shards;
  if (spec.shards > 1)
    views = std::vector<View>(views.begin() + static_cast<std::ptrdiff_t>(lo),
                              views.begin() + static_cast<std::ptrdiff_t>(hi));
  // The BVH, face geometry and face groups, before they are built (~360
  // bytes a face); the nonzeros are admitted by extract_instance once a
  // sample of the views has been cast.
  admit_memory(360.0 * static_cast<double>(mesh.num_faces()),
               fmt::format("preparing {} faces for ray casting", mesh.num_faces()), source_name(spec));
  rep.mesh_faces = mesh.num_faces();
  rep.candidate_views = views.size();
  ExtractHooks named = hooks;
  if (named.source.empty()) named.source = source_name(spec);
  ExtractOptions options = spec.options;
  options.allow_no_views = spec.shards > 1;  // a shard's candidates may all be dropped
  Instance inst = extract_instance(mesh, views, cam, options, &rep.extract, named);
  inst.name = !spec.name.empty()    ? spec.name
              : !spec.scene.empty() ? spec.scene
                                    : std::filesystem::path(spec.mesh).stem().string();
  inst.meta.insert(inst.meta.begin(), {{"source", source},
                                       {"source_hash", mesh_hash},
                                       {"views", rep.views_spec},
                                       {"degenerate_faces_dropped", std::to_string(rep.mesh.degenerate_dropped)}});
  if (spec.shards > 1)
    inst.meta.emplace_back(kShardKey,
                           fmt::format("{}/{} candidates {}-{} of {}", spec.shard, spec.shards, lo, hi, all_views));
  return inst;
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text, const std::string& what) {
  std::size_t i = 0, n = 0;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%zu%c%zu%c", &i, &slash, &n, &rest) != 3 || slash != '/' || n == 0 || i >= n ||
      text.find_first_not_of("0123456789/") != std::string::npos)
    throw InputError("", "", fmt::format("{} '{}' must be I/N with 0 <= I < N", what, text));
  return {i, n};
}

namespace {
struct ShardMeta {
  std::size_t index = 0, count = 0, lo = 0, hi = 0, all = 0;
};

ShardMeta shard_meta(const Instance& part, const std::string& name) {
  ShardMeta m;
  const std::string v = part.meta_value(kShardKey);
  char trailing = 0;
  if (v.empty() || std::sscanf(v.c_str(), "%zu/%zu candidates %zu-%zu of %zu%c", &m.index, &m.count, &m.lo, &m.hi,
                               &m.all, &trailing) != 5)
    throw InputError(name, "meta shard", "not a shard of an extraction (extract --shard I/N writes them)");
  if (m.count == 0 || m.index >= m.count) throw InputError(name, "meta shard", fmt::format("bad shard '{}'", v));
  return m;
}

// views_dropped "inside=A too_close=B", summed over the parts.
std::string summed_drops(const std::vector<Instance>& parts) {
  std::size_t inside = 0, close = 0;
  for (const auto& p : parts) {
    std::size_t a = 0, b = 0;
    std::sscanf(p.meta_value("views_dropped").c_str(), "inside=%zu too_close=%zu", &a, &b);
    inside += a;
    close += b;
  }
  return fmt::format("inside={} too_close={}", inside, close);
}

// Everything but the views, the sets and the shard's own lines must agree.
void check_same_extraction(const Instance& a, const Instance& b, const std::string& name) {
  auto strip = [](std::vector<std::pair<std::string, std::string>> meta) {
    std::erase_if(meta, [](const auto& kv) { return kv.first == kShardKey || kv.first == "views_dropped"; });
    return meta;
  };
  if (strip(a.meta) != strip(b.meta) || a.name != b.name)
    throw InputError(name, "meta", "its source, views or sampling differ from the first part's");
  if (a.face_weight != b.face_weight || a.edge_length != b.edge_length || a.edge_offsets != b.edge_offsets ||
      a.edge_faces != b.edge_faces || a.mesh.triangles != b.mesh.triangles || a.mesh.vertices != b.mesh.vertices)
    throw InputError(name, "faces", "its faces, weights, adjacency or mesh differ from the first part's");
}
}  // namespace

Instance join_shards(std::vector<Instance> parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw InputError("", "", "join needs the parts of one extraction");
  std::vector<ShardMeta> meta;
  for (std::size_t k = 0; k < parts.size(); ++k) meta.push_back(shard_meta(parts[k], names[k]));
  const std::size_t n = meta[0].count;
  std::vector<std::size_t> at(n, parts.size());
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (meta[k].count != n)
      throw InputError(names[k], "meta shard",
                       fmt::format("a shard of {} parts, the first is of {}", meta[k].count, n));
    if (at[meta[k].index] != parts.size())
      throw InputError(names[k], "meta shard",
                       fmt::format("shard {} is also {}", meta[k].index, names[at[meta[k].index]]));
    at[meta[k].index] = k;
    check_same_extraction(parts[0], parts[k], names[k]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (at[i] == parts.size()) throw InputError("", "", fmt::format("shard {}/{} is missing", i, n));
  const std::string drops = summed_drops(parts);
  Instance out = std::move(parts[at[0]]);
  for (std::size_t i = 1; i < n; ++i) {
    Instance& p = parts[at[i]];
    out.views.insert(out.views.end(), p.views.begin(), p.views.end());
    out.view_cost.insert(out.view_cost.end(), p.view_cost.begin(), p.view_cost.end());
    const auto base = static_cast<std::int64_t>(out.set_faces.size());
    out.set_faces.insert(out.set_faces.end(), p.set_faces.begin(), p.set_faces.end());
    for (std::size_t j = 1; j < p.set_offsets.size(); ++j) out.set_offsets.push_back(base + p.set_offsets[j]);
  }
  std::erase_if(out.meta, [](const auto& kv) { return kv.first == kShardKey; });
  for (auto& [k, v] : out.meta)
    if (k == "views_dropped") v = drops;
  out.finalize("join");
  return out;
}

}  // namespace vp
