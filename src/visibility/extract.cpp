#include "visibility/extract.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/error.hpp"

namespace vp {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// Barycentric sample patterns: the centroid first, then points towards the
// corners and edge midpoints, so any prefix is spread over the triangle.
constexpr double kBary[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},   {2.0 / 3, 1.0 / 6, 1.0 / 6},
                                {1.0 / 6, 2.0 / 3, 1.0 / 6},   {1.0 / 6, 1.0 / 6, 2.0 / 3},
                                {1.0 / 6, 5.0 / 12, 5.0 / 12}, {5.0 / 12, 1.0 / 6, 5.0 / 12},
                                {5.0 / 12, 5.0 / 12, 1.0 / 6}};

struct CameraTest {
  CameraFrame frame;
  Vec3 t;
  double tan_h, tan_v, near, far, cos_inc;

  CameraTest(const View& v, const Camera& c)
      : frame(camera_frame(v)),
        t(v.position),
        tan_h(std::tan(0.5 * c.hfov_deg * kDeg)),
        tan_v(std::tan(0.5 * c.vfov_deg * kDeg)),
        near(c.near),
        far(c.far),
        cos_inc(std::cos(c.incidence_deg * kDeg)) {}

  // Eq. 1 (as a pyramid), 2, 3 and 4 for point x with face normal n.
  bool passes(const Vec3& x, const Vec3& n, double& dist) const {
    Vec3 r = x - t;
    dist = r.norm();
    if (!(dist > near && dist < far)) return false;  // eq. 3, eq. 2
    double z = r.dot(frame.forward);
    if (z <= 0) return false;
    if (std::abs(r.dot(frame.right)) > z * tan_h) return false;  // eq. 1, horizontal
    if (std::abs(r.dot(frame.up)) > z * tan_v) return false;     // eq. 1, vertical
    // Eq. 4 with the normal facing the camera: angle(n, t - x) < epsilon.
    return -n.dot(r) > cos_inc * dist;
  }
};
}  // namespace

std::string to_string(SamplingMode m) { return m == SamplingMode::Faces ? "faces" : "pixels"; }

SamplingMode parse_sampling_mode(const std::string& s) {
  if (s == "faces") return SamplingMode::Faces;
  if (s == "pixels") return SamplingMode::Pixels;
  throw InputError("", "", fmt::format("unknown sampling mode '{}' (faces, pixels)", s));
}

static void faces_mode(const RayScene& scene, const View& view, const Camera& cam, const ExtractOptions& opt,
                       std::vector<FaceId>& out, std::size_t& rays_cast) {
  const TriMesh& mesh = scene.mesh();
  const FaceGeometry& g = scene.faces();
  const CameraTest test(view, cam);
  const int k = std::clamp(opt.samples, 1, 7);
  const int need = std::max(1, static_cast<int>(std::ceil(opt.min_fraction * k - 1e-9)));
  const double eps = scene.epsilon();
  std::vector<Ray> rays;
  std::vector<std::int32_t> ray_face;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& tri = mesh.triangles[f];
    for (int s = 0; s < k; ++s) {
      Vec3 x = kBary[s][0] * mesh.vertices[tri[0]] + kBary[s][1] * mesh.vertices[tri[1]] +
               kBary[s][2] * mesh.vertices[tri[2]];
      double dist;
      if (!test.passes(x, g.normal[f], dist)) continue;
      // Stop short of the face itself: the epsilon is scaled to the scene.
      rays.push_back(Ray{view.position, (x - view.position) / dist, dist - eps});
      ray_face.push_back(static_cast<std::int32_t>(f));
    }
  }
  std::vector<std::uint8_t> blocked;
  scene.occluded(rays, blocked);
  rays_cast += rays.size();
  // Rays of one face are contiguous and faces ascend: count runs.
  for (std::size_t i = 0; i < rays.size();) {
    std::size_t j = i;
    int seen = 0;
    while (j < rays.size() && ray_face[j] == ray_face[i]) seen += blocked[j++] ? 0 : 1;
    if (seen >= need) out.push_back(FaceId(ray_face[i]));
    i = j;
  }
}

static void pixels_mode(const RayScene& scene, const View& view, const Camera& cam, const ExtractOptions& opt,
                        std::vector<FaceId>& out, std::size_t& rays_cast) {
  const FaceGeometry& g = scene.faces();
  const CameraTest test(view, cam);
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i) {
      double x = (2.0 * (i + 0.5) / cam.width - 1.0) * test.tan_h;
      double y = (1.0 - 2.0 * (j + 0.5) / cam.height) * test.tan_v;
      Vec3 d = (test.frame.forward + x * test.frame.right + y * test.frame.up).normalized();
      rays.push_back(Ray{view.position, d, cam.far});
    }
  std::vector<Hit> hits;
  scene.intersect(rays, hits);
  rays_cast += rays.size();
  std::unordered_map<std::int32_t, int> count;
  for (std::size_t r = 0; r < rays.size(); ++r) {
    const Hit& h = hits[r];
    if (h.face < 0) continue;
    // The hit point must satisfy the same constraints as in faces mode (the
    // pyramid test is implied by the pixel grid, up to the pixel border).
    Vec3 n = g.normal[h.face];
    if (!(h.t > cam.near && h.t < cam.far)) continue;
    if (!(-n.dot(rays[r].direction) > test.cos_inc)) continue;
    ++count[h.face];
  }
  for (const auto& [f, c] : count)
    if (c >= opt.min_hits) out.push_back(FaceId(f));
  std::sort(out.begin(), out.end());
}

std::vector<std::vector<FaceId>> visible_faces(const RayScene& scene, const std::vector<View>& views, const Camera& cam,
                                               const ExtractOptions& opt, std::size_t* rays_cast) {
  std::vector<std::vector<FaceId>> seen(views.size());
  std::vector<std::size_t> rays(views.size(), 0);
  auto body = [&] {
    tbb::parallel_for(std::size_t(0), views.size(), [&](std::size_t v) {
      if (opt.mode == SamplingMode::Faces)
        faces_mode(scene, views[v], cam, opt, seen[v], rays[v]);
      else
        pixels_mode(scene, views[v], cam, opt, seen[v], rays[v]);
    });
  };
  // Each view writes only its own slot, so the result is the same for any
  // number of threads.
  if (opt.threads > 0) {
    tbb::task_arena arena(opt.threads);
    arena.execute(body);
  } else {
    body();
  }
  if (rays_cast) {
    *rays_cast = 0;
    for (auto r : rays) *rays_cast += r;
  }
  return seen;
}

std::vector<View> filter_views(const RayScene& scene, const std::vector<View>& views, double min_clearance,
                               bool drop_inside, ExtractStats& stats) {
  std::vector<View> kept;
  std::vector<std::uint8_t> status(views.size(), 0);  // 0 keep, 1 inside, 2 close
  tbb::parallel_for(std::size_t(0), views.size(), [&](std::size_t i) {
    if (drop_inside && scene.inside(views[i].position))
      status[i] = 1;
    else if (min_clearance > 0 && scene.distance_to_surface(views[i].position, min_clearance) < min_clearance)
      status[i] = 2;
  });
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (status[i] == 0)
      kept.push_back(views[i]);
    else if (status[i] == 1)
      ++stats.dropped_inside;
    else
      ++stats.dropped_close;
  }
  return kept;
}

Instance extract_instance(const TriMesh& mesh, const std::vector<View>& views_in, const Camera& cam,
                          const ExtractOptions& opt, ExtractStats* stats_out) {
  auto t0 = std::chrono::steady_clock::now();
  cam.validate("--camera");
  if (opt.samples < 1 || opt.samples > 7) throw InputError("", "", "--samples must be in [1, 7]");
  if (!(opt.min_fraction > 0 && opt.min_fraction <= 1)) throw InputError("", "", "--min-fraction must be in (0, 1]");
  if (opt.min_hits < 1) throw InputError("", "", "--min-hits must be >= 1");
  ExtractStats stats;
  stats.views_in = views_in.size();
  RayScene scene(mesh);
  double clearance = opt.min_clearance < 0 ? cam.near : opt.min_clearance;
  std::vector<View> views = filter_views(scene, views_in, clearance, opt.drop_inside, stats);
  if (views.empty())
    throw InputError("", "",
                     fmt::format("all {} candidate views were dropped ({} inside the solid, {} too close)",
                                 views_in.size(), stats.dropped_inside, stats.dropped_close));
  auto seen = visible_faces(scene, views, cam, opt, &stats.rays);

  Instance inst;
  inst.views = views;
  inst.camera = cam;
  inst.mesh = mesh;
  for (const auto& v : views) inst.view_cost.push_back(v.cost);
  inst.face_weight = scene.faces().area;
  for (const auto& s : seen) {
    inst.set_faces.insert(inst.set_faces.end(), s.begin(), s.end());
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  MeshEdges edges = build_edges(mesh);
  inst.edge_length = edges.length;
  inst.edge_offsets = edges.offsets;
  inst.edge_faces = edges.faces;
  inst.meta.emplace_back("sampling", to_string(opt.mode));
  if (opt.mode == SamplingMode::Faces)
    inst.meta.emplace_back("samples", fmt::format("{} min_fraction={}", opt.samples, opt.min_fraction));
  else
    inst.meta.emplace_back("pixels", fmt::format("{}x{} min_hits={}", cam.width, cam.height, opt.min_hits));
  inst.meta.emplace_back("views_dropped",
                         fmt::format("inside={} too_close={}", stats.dropped_inside, stats.dropped_close));
  inst.finalize("extraction");
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats_out) *stats_out = stats;
  return inst;
}

}  // namespace vp
