#include "visibility/extract.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/error.hpp"
#include "core/memory.hpp"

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

  // Eq. 1 (as a pyramid), 2, 3 and 4 for point x with face normal n. The
  // tests without a square root come first (most faces fail one of them);
  // the conjunction, and so the instance, is the same in any order.
  bool passes(const Vec3& x, const Vec3& n, double& dist) const {
    Vec3 r = x - t;
    double z = r.dot(frame.forward);
    if (z <= 0) return false;
    if (std::abs(r.dot(frame.right)) > z * tan_h) return false;  // eq. 1, horizontal
    if (std::abs(r.dot(frame.up)) > z * tan_v) return false;     // eq. 1, vertical
    // Eq. 4 with the normal facing the camera: angle(n, t - x) < epsilon;
    // with epsilon <= 90 degrees a back face fails it before the distance.
    double facing = -n.dot(r);
    if (cos_inc >= 0 && !(facing > 0)) return false;
    dist = r.norm();
    if (!(dist > near && dist < far)) return false;  // eq. 3, eq. 2
    return facing > cos_inc * dist;
  }
};
}  // namespace

std::string to_string(SamplingMode m) { return m == SamplingMode::Faces ? "faces" : "pixels"; }

SamplingMode parse_sampling_mode(const std::string& s) {
  if (s == "faces") return SamplingMode::Faces;
  if (s == "pixels") return SamplingMode::Pixels;
  throw InputError("", "", fmt::format("unknown sampling mode '{}' (faces, pixels)", s));
}

// Interleaves the low 10 bits of x and y (a Morton code): nearby image
// positions get nearby keys.
static std::uint32_t morton2(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0x3FF;
    v = (v | (v << 8)) & 0x00FF00FF;
    v = (v | (v << 4)) & 0x0F0F0F0F;
    v = (v | (v << 2)) & 0x33333333;
    v = (v | (v << 1)) & 0x55555555;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

// Occlusion of one view's rays in packets: the rays, all from the camera and
// inside its pyramid (eq. 1), are sorted by where they cross the image plane
// (Morton order of a 1024 x 1024 grid), so each packet of 16 shares a small
// cone of directions. blocked is returned in the rays' own order.
static void occluded_in_tiles(const RayScene& scene, const CameraTest& test, const std::vector<Ray>& rays,
                              std::vector<std::uint8_t>& blocked) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> key(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Vec3& d = rays[i].direction;
    double z = std::max(d.dot(test.frame.forward), 1e-12);
    double u = std::clamp(0.5 + 0.5 * d.dot(test.frame.right) / (z * test.tan_h), 0.0, 1.0);
    double v = std::clamp(0.5 + 0.5 * d.dot(test.frame.up) / (z * test.tan_v), 0.0, 1.0);
    key[i] = {morton2(static_cast<std::uint32_t>(u * 1023.0), static_cast<std::uint32_t>(v * 1023.0)),
              static_cast<std::uint32_t>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<Ray> sorted(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i) sorted[i] = rays[key[i].second];
  std::vector<std::uint8_t> sorted_blocked;
  scene.occluded(sorted, sorted_blocked, RayScene::Cast::Packet);
  blocked.assign(rays.size(), 0);
  for (std::size_t i = 0; i < rays.size(); ++i) blocked[key[i].second] = sorted_blocked[i];
}

// Faces in spatially coherent groups with a bounding sphere and a normal
// cone, so that a view can reject a whole group that lies outside its
// pyramid or range or faces away from it before testing its faces one by one.
struct FaceClusters {
  struct Cluster {
    std::uint32_t begin, end;  // into order
    Vec3 centre;
    double radius;    // bounds every vertex, so every sample point
    Vec3 axis;        // unit mean normal (zero: no cone, never culled by it)
    double cone_deg;  // every unit normal of the group lies within this angle of axis
  };
  std::vector<std::int32_t> order;  // face ids, group by group
  std::vector<Vec3> points;         // the faces' sample points in that order, `samples` a face
  std::vector<Vec3> normals;        // the faces' normals in that order
  int samples = 1;
  std::vector<Cluster> clusters;
};

// Face ids in Morton order of their centroids, unless the file's own order
// is already more local (grid-ordered procedural meshes): consecutive rays
// then stay close, which Embree's traversal and the groups' bounds both need.
static std::vector<std::int32_t> locality_order(const TriMesh& mesh, const FaceGeometry& g) {
  const Aabb box = mesh.bounds();
  const Vec3 span = (box.hi - box.lo).cwiseMax(Vec3::Constant(1e-300));
  auto spread3 = [](std::uint64_t v) {
    std::uint64_t r = 0;
    for (int b = 0; b < 10; ++b) r |= ((v >> b) & 1u) << (3 * b);
    return r;
  };
  std::vector<std::pair<std::uint64_t, std::int32_t>> key(mesh.num_faces());
  for (std::size_t f = 0; f < key.size(); ++f) {
    std::uint64_t code = 0;
    for (int a = 0; a < 3; ++a)
      code |=
          spread3(static_cast<std::uint32_t>(std::clamp((g.centroid[f][a] - box.lo[a]) / span[a], 0.0, 1.0) * 1023.0))
          << a;
    key[f] = {code, static_cast<std::int32_t>(f)};
  }
  std::sort(key.begin(), key.end());
  std::vector<std::int32_t> morton(key.size()), file(key.size());
  for (std::size_t i = 0; i < key.size(); ++i) morton[i] = key[i].second, file[i] = static_cast<std::int32_t>(i);
  auto path_length = [&](const std::vector<std::int32_t>& order) {
    double len = 0;
    for (std::size_t i = 1; i < order.size(); ++i) len += (g.centroid[order[i]] - g.centroid[order[i - 1]]).norm();
    return len;
  };
  return path_length(morton) < path_length(file) ? morton : file;
}

// Bounding sphere of the group's vertices and cone of its unit normals.
static void bound_group(const TriMesh& mesh, const FaceGeometry& g, const std::vector<std::int32_t>& order,
                        double slack, FaceClusters::Cluster& c) {
  Aabb box;
  Vec3 n_sum = Vec3::Zero();
  for (std::uint32_t i = c.begin; i < c.end; ++i) {
    for (auto v : mesh.triangles[order[i]]) box.extend(mesh.vertices[v]);
    if (g.normal[order[i]].allFinite()) n_sum += g.normal[order[i]];
  }
  c.centre = box.centre();
  c.radius = 0;
  for (std::uint32_t i = c.begin; i < c.end; ++i)
    for (auto v : mesh.triangles[order[i]]) c.radius = std::max(c.radius, (mesh.vertices[v] - c.centre).norm());
  c.radius += slack;
  c.axis = Vec3::Zero();
  c.cone_deg = 180;
  if (!(n_sum.norm() > 1e-12)) return;
  c.axis = n_sum.normalized();
  double min_cos = 1;
  for (std::uint32_t i = c.begin; i < c.end; ++i) {
    const Vec3& n = g.normal[order[i]];
    // A face whose normal is not a unit vector never passes eq. 4.
    if (n.allFinite() && n.norm() > 0.5) min_cos = std::min(min_cos, c.axis.dot(n));
  }
  c.cone_deg = std::acos(std::clamp(min_cos, -1.0, 1.0)) / kDeg + 1e-6;
}

static FaceClusters make_clusters(const TriMesh& mesh, const FaceGeometry& g, int samples) {
  constexpr std::uint32_t kSize = 16;
  FaceClusters out;
  out.order = locality_order(mesh, g);
  out.samples = samples;
  for (std::int32_t f : out.order) {
    const auto& tri = mesh.triangles[f];
    out.normals.push_back(g.normal[f]);
    for (int s = 0; s < samples; ++s)
      out.points.push_back(kBary[s][0] * mesh.vertices[tri[0]] + kBary[s][1] * mesh.vertices[tri[1]] +
                           kBary[s][2] * mesh.vertices[tri[2]]);
  }
  const double slack = 1e-6 * mesh.bounds().diagonal();  // rounding: culling must stay conservative
  const auto n = static_cast<std::uint32_t>(out.order.size());
  for (std::uint32_t b = 0; b < n; b += kSize) {
    FaceClusters::Cluster c{};
    c.begin = b;
    c.end = std::min(b + kSize, n);
    bound_group(mesh, g, out.order, slack, c);
    out.clusters.push_back(c);
  }
  return out;
}

// True when no point of the group can pass eq. 1-4 for this camera.
static bool culled(const FaceClusters::Cluster& c, const CameraTest& test) {
  const Vec3 d = c.centre - test.t;
  const double dist = d.norm();
  if (dist - c.radius >= test.far || dist + c.radius <= test.near) return true;  // eq. 2, eq. 3
  if (d.dot(test.frame.forward) + c.radius <= 0) return true;                    // behind the camera
  const Vec3 planes[4] = {
      test.frame.right - test.tan_h * test.frame.forward, -test.frame.right - test.tan_h * test.frame.forward,
      test.frame.up - test.tan_v * test.frame.forward, -test.frame.up - test.tan_v * test.frame.forward};
  for (const Vec3& p : planes)
    if (p.dot(d) > c.radius * p.norm()) return true;  // eq. 1: wholly outside one side
  if (c.axis.isZero() || dist <= c.radius || test.cos_inc < 0) return false;
  // Eq. 4: for x in the sphere and n in the cone, n.(t - x) is at most
  // |t - c| cos(max(0, angle(axis, t - c) - cone)) + radius, and |t - x| is
  // at least |t - c| - radius.
  const double theta = std::acos(std::clamp(-d.dot(c.axis) / dist, -1.0, 1.0)) / kDeg;
  const double best_facing = dist * std::cos(std::max(0.0, theta - c.cone_deg) * kDeg) + c.radius;
  return best_facing <= test.cos_inc * (dist - c.radius);
}

static void faces_mode(const RayScene& scene, const FaceClusters& groups, const View& view, const Camera& cam,
                       const ExtractOptions& opt, std::vector<FaceId>& out, std::size_t& rays_cast) {
  const CameraTest test(view, cam);
  const int k = std::clamp(opt.samples, 1, 7);
  const int need = std::max(1, static_cast<int>(std::ceil(opt.min_fraction * k - 1e-9)));
  const double eps = scene.epsilon();
  // One buffer set per thread, reused from view to view (no allocation or
  // page faults per view).
  thread_local std::vector<Ray> rays;
  thread_local std::vector<std::int32_t> ray_face;
  thread_local std::vector<std::uint8_t> blocked;
  rays.clear();
  ray_face.clear();
  for (const auto& c : groups.clusters) {
    if (culled(c, test)) continue;
    for (std::uint32_t i = c.begin; i < c.end; ++i) {
      for (int s = 0; s < k; ++s) {
        const Vec3& x = groups.points[static_cast<std::size_t>(i) * k + s];
        double dist;
        if (!test.passes(x, groups.normals[i], dist)) continue;
        // Stop short of the face itself: the epsilon is scaled to the scene.
        rays.push_back(Ray{view.position, (x - view.position) / dist, dist - eps});
        ray_face.push_back(groups.order[i]);
      }
    }
  }
  if (opt.cast == RayScene::Cast::Packet)
    occluded_in_tiles(scene, test, rays, blocked);
  else
    scene.occluded(rays, blocked);
  rays_cast += rays.size();
  // Rays of one face are contiguous (faces in group order): count runs,
  // mark the faces seen, and list them in ascending order.
  thread_local std::vector<std::uint8_t> seen_face;
  seen_face.assign(groups.order.size(), 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < rays.size();) {
    std::size_t j = i;
    int seen = 0;
    while (j < rays.size() && ray_face[j] == ray_face[i]) seen += blocked[j++] ? 0 : 1;
    if (seen >= need) seen_face[ray_face[i]] = 1, ++count;
    i = j;
  }
  out.reserve(count);  // exactly: the lists of all views are the extraction's largest part
  for (std::size_t f = 0; f < seen_face.size(); ++f)
    if (seen_face[f]) out.push_back(FaceId(static_cast<std::int32_t>(f)));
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
  out.reserve(count.size());
  for (const auto& [f, c] : count)
    if (c >= opt.min_hits) out.push_back(FaceId(f));
  std::sort(out.begin(), out.end());
}

namespace {
// Casts views[order[lo..hi)] into seen and rays (each view writes only its
// own slot, so the result is the same for any number of threads).
struct CastJob {
  const RayScene& scene;
  const FaceClusters& groups;
  const std::vector<View>& views;
  const Camera& cam;
  const ExtractOptions& opt;
  std::vector<std::vector<FaceId>>& seen;
  std::vector<std::size_t>& rays;
  const ExtractHooks* hooks = nullptr;
  std::atomic<std::size_t> done{0};

  void run(const std::vector<std::size_t>& order, std::size_t lo, std::size_t hi) {
    auto body = [&] {
      tbb::parallel_for(lo, hi, [&](std::size_t i) {
        const std::size_t v = order[i];
        if (opt.mode == SamplingMode::Faces)
          faces_mode(scene, groups, views[v], cam, opt, seen[v], rays[v]);
        else
          pixels_mode(scene, views[v], cam, opt, seen[v], rays[v]);
        const std::size_t d = ++done;
        if (hooks && hooks->progress) hooks->progress(d, views.size());
      });
    };
    if (opt.threads > 0) {
      tbb::task_arena arena(opt.threads);
      arena.execute(body);
    } else {
      body();
    }
  }
};

FaceClusters groups_for(const RayScene& scene, const ExtractOptions& opt) {
  return opt.mode == SamplingMode::Faces ? make_clusters(scene.mesh(), scene.faces(), std::clamp(opt.samples, 1, 7))
                                         : FaceClusters{};
}

std::size_t sum(const std::vector<std::size_t>& v) {
  std::size_t s = 0;
  for (auto x : v) s += x;
  return s;
}

// The bytes the instance will hold beyond what is resident when the
// estimate is made (the mesh, the BVH and the face groups are): per nonzero
// its two CSR directions and their 16-bit copies where ids fit, at least the
// 8 bytes of the seen lists and the first direction side by side; per face
// the mesh copy, weights, adjacency (about 1.5 edges a face) and the
// transposes finalize builds; per view the pose, cost and offset.
double instance_bytes(const TriMesh& mesh, std::size_t views, double nnz, double file_bytes_per_nnz) {
  const double m = static_cast<double>(mesh.num_faces()), n = static_cast<double>(views);
  const double per_nnz = 8.0 + (m <= 65536 ? 2.0 : 0.0) + (n <= 65536 ? 2.0 : 0.0);
  const double edges = 1.5 * m;
  const double per_mesh = 24.0 * static_cast<double>(mesh.vertices.size()) + 12.0 * m;
  const double faces = per_mesh + 8.0 * m + edges * (8.0 + 8.0 + 8.0) + m * (8.0 + 8.0 + 12.0);
  return std::max(8.0, per_nnz + file_bytes_per_nnz) * nnz + faces + 96.0 * n;
}
}  // namespace

std::vector<std::vector<FaceId>> visible_faces(const RayScene& scene, const std::vector<View>& views, const Camera& cam,
                                               const ExtractOptions& opt, std::size_t* rays_cast) {
  std::vector<std::vector<FaceId>> seen(views.size());
  std::vector<std::size_t> rays(views.size(), 0);
  const FaceClusters groups = groups_for(scene, opt);
  std::vector<std::size_t> order(views.size());
  for (std::size_t v = 0; v < order.size(); ++v) order[v] = v;
  CastJob job{scene, groups, views, cam, opt, seen, rays};
  job.run(order, 0, order.size());
  if (rays_cast) *rays_cast = sum(rays);
  return seen;
}

// A sample of up to 16 views spread over the list is cast first; its mean
// set size gives the estimate, which is admitted and reported before the
// rest are cast.
static std::vector<std::vector<FaceId>> cast_estimated(const RayScene& scene, const std::vector<View>& views,
                                                       const Camera& cam, const ExtractOptions& opt,
                                                       const ExtractHooks& hooks, std::size_t& rays_cast) {
  const std::size_t n = views.size(), s = std::min<std::size_t>(n, 16);
  std::vector<std::size_t> order;
  std::vector<std::uint8_t> sampled(n, 0);
  for (std::size_t k = 0; k < s; ++k) {
    order.push_back((2 * k + 1) * n / (2 * s));
    sampled[order.back()] = 1;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (!sampled[v]) order.push_back(v);
  std::vector<std::vector<FaceId>> seen(n);
  std::vector<std::size_t> rays(n, 0);
  const FaceClusters groups = groups_for(scene, opt);
  CastJob job{scene, groups, views, cam, opt, seen, rays, &hooks};
  job.run(order, 0, s);
  ExtractEstimate est{.views = n, .sampled_views = s};
  for (std::size_t k = 0; k < s; ++k) est.nonzeros += static_cast<double>(seen[order[k]].size());
  est.nonzeros *= static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(s, 1));
  est.resident_bytes = resident_bytes();
  est.peak_bytes = est.resident_bytes + instance_bytes(scene.mesh(), n, est.nonzeros, hooks.output_bytes_per_nonzero);
  admit_memory(est.peak_bytes,
               fmt::format("extracting {} views x {} faces (about {:.3g} nonzeros, from {} sampled views)", n,
                           scene.mesh().num_faces(), est.nonzeros, s),
               hooks.source);
  if (hooks.estimate) hooks.estimate(est);
  job.run(order, s, n);
  rays_cast = sum(rays);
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
                          const ExtractOptions& opt, ExtractStats* stats_out, const ExtractHooks& hooks) {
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
  if (views.empty() && !opt.allow_no_views)
    throw InputError("", "",
                     fmt::format("all {} candidate views were dropped ({} inside the solid, {} too close)",
                                 views_in.size(), stats.dropped_inside, stats.dropped_close));
  auto seen = cast_estimated(scene, views, cam, opt, hooks, stats.rays);

  Instance inst;
  inst.views = views;
  inst.camera = cam;
  inst.mesh = mesh;
  for (const auto& v : views) inst.view_cost.push_back(v.cost);
  inst.face_weight = scene.faces().area;
  std::size_t nnz = 0;
  for (const auto& s : seen) nnz += s.size();
  inst.set_faces.reserve(nnz);
  advise_huge_pages(inst.set_faces.data(), nnz * sizeof(FaceId));
  // Each view's list is freed once copied and the free pages returned, so
  // the lists and the instance's transposes are never resident together.
  for (auto& s : seen) {
    inst.set_faces.insert(inst.set_faces.end(), s.begin(), s.end());
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
    std::vector<FaceId>().swap(s);
  }
  release_free_memory();
  MeshEdges edges = build_edges(mesh);
  inst.edge_length = std::move(edges.length);
  inst.edge_offsets = std::move(edges.offsets);
  inst.edge_faces = std::move(edges.faces);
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
