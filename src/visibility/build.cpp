#include "visibility/build.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/memory.hpp"
#include "mesh/scenes.hpp"
#include "views/views.hpp"

namespace vp {

namespace {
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
  // The BVH, face geometry and face groups, before they are built (~360
  // bytes a face); the nonzeros are admitted by extract_instance once a
  // sample of the views has been cast.
  admit_memory(360.0 * static_cast<double>(mesh.num_faces()),
               fmt::format("preparing {} faces for ray casting", mesh.num_faces()), source_name(spec));
  rep.mesh_faces = mesh.num_faces();
  rep.candidate_views = views.size();
  ExtractHooks named = hooks;
  if (named.source.empty()) named.source = source_name(spec);
  Instance inst = extract_instance(mesh, views, cam, spec.options, &rep.extract, named);
  inst.name = !spec.name.empty()    ? spec.name
              : !spec.scene.empty() ? spec.scene
                                    : std::filesystem::path(spec.mesh).stem().string();
  inst.meta.insert(inst.meta.begin(), {{"source", source},
                                       {"source_hash", mesh_hash},
                                       {"views", rep.views_spec},
                                       {"degenerate_faces_dropped", std::to_string(rep.mesh.degenerate_dropped)}});
  return inst;
}

}  // namespace vp
