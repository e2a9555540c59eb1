#include "visibility/ray_scene.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <limits>
#include <stdexcept>

namespace vp {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

namespace {
[[noreturn]] void embree_fail(RTCDevice d, const char* what) {
  throw std::runtime_error(fmt::format("Embree error {} in {}", static_cast<int>(rtcGetDeviceError(d)), what));
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = p - b;
  double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  Vec3 cp = p - c;
  double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct PointQueryData {
  const TriMesh* mesh;
  double best;
};

bool point_query_cb(RTCPointQueryFunctionArguments* args) {
  auto* d = static_cast<PointQueryData*>(args->userPtr);
  const auto& t = d->mesh->triangles[args->primID];
  Vec3 p(args->query->x, args->query->y, args->query->z);
  Vec3 q = closest_on_triangle(p, d->mesh->vertices[t[0]], d->mesh->vertices[t[1]], d->mesh->vertices[t[2]]);
  double dist = (q - p).norm();
  if (dist < d->best) {
    d->best = dist;
    args->query->radius = static_cast<float>(dist);
    return true;
  }
  return false;
}

void fill(RTCRay& r, const Ray& ray) {
  r.org_x = static_cast<float>(ray.origin.x());
  r.org_y = static_cast<float>(ray.origin.y());
  r.org_z = static_cast<float>(ray.origin.z());
  r.dir_x = static_cast<float>(ray.direction.x());
  r.dir_y = static_cast<float>(ray.direction.y());
  r.dir_z = static_cast<float>(ray.direction.z());
  r.tnear = 0.0f;
  r.tfar = static_cast<float>(ray.tfar);
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
}
}  // namespace

RayScene::RayScene(const TriMesh& mesh) : impl_(std::make_unique<Impl>()), mesh_(mesh) {
  geom_ = face_geometry(mesh);
  eps_ = 1e-5 * mesh.bounds().diagonal();
  MeshEdges edges = build_edges(mesh);
  closed_ = true;
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (edges.degree(e) != 2) closed_ = false;

  // Threads: Embree only builds here; traversal runs on the caller's (TBB) threads.
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  if (!v || !idx) embree_fail(impl_->device, "buffer allocation");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) idx[3 * f + k] = static_cast<unsigned>(mesh.triangles[f][k]);
  rtcSetGeometryPointQueryFunction(g, point_query_cb);
  rtcCommitGeometry(g);
  rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) embree_fail(impl_->device, "scene build");
}

RayScene::~RayScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

void RayScene::occluded(const std::vector<Ray>& rays, std::vector<std::uint8_t>& blocked, Cast cast) const {
  blocked.assign(rays.size(), 0);
  if (cast == Cast::Packet) {
    occluded_packets(rays, blocked);
    return;
  }
  constexpr std::size_t kBatch = 256;
  std::vector<RTCRay> buf(kBatch);
  RTCIntersectContext ctx;
  for (std::size_t start = 0; start < rays.size(); start += kBatch) {
    std::size_t n = std::min(kBatch, rays.size() - start);
    for (std::size_t i = 0; i < n; ++i) fill(buf[i], rays[start + i]);
    rtcInitIntersectContext(&ctx);
    // Incoherent rays: the stream API lets Embree reorder them.
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    rtcOccluded1M(impl_->scene, &ctx, buf.data(), static_cast<unsigned>(n), sizeof(RTCRay));
    for (std::size_t i = 0; i < n; ++i) blocked[start + i] = buf[i].tfar < 0 ? 1 : 0;
  }
}

void RayScene::occluded_packets(const std::vector<Ray>& rays, std::vector<std::uint8_t>& blocked) const {
  constexpr std::size_t kLanes = 16;
  // rtcOccluded16 needs the packet and its valid mask 64-byte aligned; on
  // the heap (aligned new) so that no stack layout, a sanitizer's included,
  // can break that.
  struct alignas(64) Buffers {
    RTCRay16 packet;
    alignas(64) int valid[kLanes];
  };
  const auto buffers = std::make_unique<Buffers>();
  RTCRay16& packet = buffers->packet;
  int* valid = buffers->valid;
  RTCIntersectContext ctx;
  for (std::size_t start = 0; start < rays.size(); start += kLanes) {
    std::size_t n = std::min(kLanes, rays.size() - start);
    for (std::size_t i = 0; i < kLanes; ++i) {
      // Idle lanes repeat the last ray (valid = 0 keeps Embree from tracing them).
      const Ray& r = rays[start + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      packet.org_x[i] = static_cast<float>(r.origin.x());
      packet.org_y[i] = static_cast<float>(r.origin.y());
      packet.org_z[i] = static_cast<float>(r.origin.z());
      packet.dir_x[i] = static_cast<float>(r.direction.x());
      packet.dir_y[i] = static_cast<float>(r.direction.y());
      packet.dir_z[i] = static_cast<float>(r.direction.z());
      packet.tnear[i] = 0.0f;
      packet.tfar[i] = static_cast<float>(r.tfar);
      packet.time[i] = 0.0f;
      packet.mask[i] = 0xFFFFFFFFu;
      packet.id[i] = 0;
      packet.flags[i] = 0;
    }
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcOccluded16(valid, impl_->scene, &ctx, &packet);
    for (std::size_t i = 0; i < n; ++i) blocked[start + i] = packet.tfar[i] < 0 ? 1 : 0;
  }
}

void RayScene::intersect(const std::vector<Ray>& rays, std::vector<Hit>& hits) const {
  constexpr std::size_t kBatch = 256;
  hits.assign(rays.size(), Hit{-1, 0});
  std::vector<RTCRayHit> buf(kBatch);
  RTCIntersectContext ctx;
  for (std::size_t start = 0; start < rays.size(); start += kBatch) {
    std::size_t n = std::min(kBatch, rays.size() - start);
    for (std::size_t i = 0; i < n; ++i) {
      fill(buf[i].ray, rays[start + i]);
      buf[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
      buf[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcInitIntersectContext(&ctx);
    rtcIntersect1M(impl_->scene, &ctx, buf.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i)
      if (buf[i].hit.geomID != RTC_INVALID_GEOMETRY_ID)
        hits[start + i] = Hit{static_cast<std::int32_t>(buf[i].hit.primID), buf[i].ray.tfar};
  }
}

std::optional<Hit> RayScene::intersect1(const Vec3& origin, const Vec3& dir, double tfar) const {
  RTCRayHit rh;
  fill(rh.ray, Ray{origin, dir, tfar});
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{static_cast<std::int32_t>(rh.hit.primID), rh.ray.tfar};
}

double RayScene::distance_to_surface(const Vec3& p, double max_radius) const {
  RTCPointQuery q;
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
  q.radius = static_cast<float>(max_radius);
  q.time = 0.0f;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  PointQueryData data{&mesh_, max_radius};
  rtcPointQuery(impl_->scene, &q, &ctx, nullptr, &data);
  return data.best;
}

bool RayScene::inside(const Vec3& p) const {
  if (!closed_) return false;
  // Three fixed, non-axis-aligned directions avoid grazing edges of
  // axis-aligned meshes.
  const Vec3 dirs[3] = {Vec3(0.5773, 0.5774, 0.5775).normalized(), Vec3(-0.6, 0.31, -0.74).normalized(),
                        Vec3(0.21, -0.87, 0.45).normalized()};
  int back = 0;
  for (const auto& d : dirs) {
    auto h = intersect1(p, d, std::numeric_limits<float>::infinity());
    if (h && geom_.normal[h->face].dot(d) > 0) ++back;
  }
  return back >= 2;
}

}  // namespace vp
