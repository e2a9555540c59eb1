#include "explore/descriptor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace vp {

namespace {
constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }
double azimuth(const Vec3& r) { return std::atan2(r.y(), r.x()); }
double elevation(const Vec3& r) { return std::atan2(r.z(), std::hypot(r.x(), r.y())); }
}  // namespace

VoxelGrid VoxelGrid::around(const std::vector<Vec3>& pts, double size, double margin) {
  if (size <= 0) throw std::invalid_argument("voxel size must be > 0");
  Aabb b;
  for (const auto& p : pts) b.extend(p);
  if (pts.empty()) b.extend(Vec3::Zero());
  VoxelGrid g;
  g.size = size;
  g.origin = b.lo - Vec3::Constant(margin);
  Vec3 ext = b.hi - b.lo + Vec3::Constant(2 * margin);
  g.nx = std::max(1, static_cast<int>(std::ceil(ext.x() / size)));
  g.ny = std::max(1, static_cast<int>(std::ceil(ext.y() / size)));
  g.nz = std::max(1, static_cast<int>(std::ceil(ext.z() / size)));
  if (static_cast<double>(g.nx) * g.ny * g.nz > 5e7)
    throw std::invalid_argument("more than 5e7 voxels: use larger voxels");
  return g;
}

std::int64_t VoxelGrid::locate(const Vec3& p) const {
  Vec3 q = (p - origin) / size;
  int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y())),
      z = static_cast<int>(std::floor(q.z()));
  if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return -1;
  return index(x, y, z);
}

void VoxelGrid::coords(std::int64_t k, int& x, int& y, int& z) const {
  x = static_cast<int>(k % nx);
  y = static_cast<int>((k / nx) % ny);
  z = static_cast<int>(k / (static_cast<std::int64_t>(nx) * ny));
}

Vec3 VoxelGrid::centre(std::int64_t k) const {
  int x, y, z;
  coords(k, x, y, z);
  return origin + size * Vec3(x + 0.5, y + 0.5, z + 0.5);
}

std::vector<std::int64_t> traverse(const VoxelGrid& g, const Vec3& a, const Vec3& b) {
  std::vector<std::int64_t> out;
  Vec3 d = b - a;
  // Clip the segment to the grid box (slab method).
  double t0 = 0, t1 = 1;
  Vec3 lo = g.origin, hi = g.origin + g.size * Vec3(g.nx, g.ny, g.nz);
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (a[k] < lo[k] || a[k] > hi[k]) return out;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return out;
  }
  Vec3 p = a + t0 * d, q = a + t1 * d;
  int n[3] = {g.nx, g.ny, g.nz};
  int cell[3], end[3], step[3];
  double tmax[3], tdelta[3];
  for (int k = 0; k < 3; ++k) {
    cell[k] = std::clamp(static_cast<int>(std::floor((p[k] - g.origin[k]) / g.size)), 0, n[k] - 1);
    end[k] = std::clamp(static_cast<int>(std::floor((q[k] - g.origin[k]) / g.size)), 0, n[k] - 1);
    if (d[k] > 0) {
      step[k] = 1;
      tmax[k] = t0 + ((g.origin[k] + (cell[k] + 1) * g.size) - p[k]) / d[k];
      tdelta[k] = g.size / d[k];
    } else if (d[k] < 0) {
      step[k] = -1;
      tmax[k] = t0 + ((g.origin[k] + cell[k] * g.size) - p[k]) / d[k];
      tdelta[k] = -g.size / d[k];
    } else {
      step[k] = 0;
      tmax[k] = std::numeric_limits<double>::infinity();
      tdelta[k] = std::numeric_limits<double>::infinity();
    }
  }
  const std::size_t limit = static_cast<std::size_t>(g.nx + g.ny + g.nz) + 3;
  for (std::size_t it = 0; it < limit; ++it) {
    out.push_back(g.index(cell[0], cell[1], cell[2]));
    if (cell[0] == end[0] && cell[1] == end[1] && cell[2] == end[2]) break;
    int k = tmax[0] < tmax[1] ? (tmax[0] < tmax[2] ? 0 : 2) : (tmax[1] < tmax[2] ? 1 : 2);
    if (tmax[k] > t1 + 1e-12) break;
    cell[k] += step[k];
    if (cell[k] < 0 || cell[k] >= n[k]) break;
    tmax[k] += tdelta[k];
  }
  return out;
}

double ang_delta(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * kPi);
  return d > kPi ? 2 * kPi - d : d;
}

bool in_view(const CameraModel& cam, const Pose& h, const Vec3& x) {
  Vec3 r = x - h.t;
  double dist = r.norm();
  if (!(dist < cam.far) || !(dist > cam.near)) return false;  // eq. (2), (3)
  double half = 0.5 * deg(cam.fov_deg);
  return ang_delta(h.yaw, azimuth(r)) <= half && ang_delta(h.tilt, elevation(r)) <= half;  // eq. (1)
}

Descriptor::Descriptor(const VoxelGrid& g, double sigma_deg) : g_(g) {
  if (!(sigma_deg > 0) || sigma_deg > 180) throw std::invalid_argument("sigma must be in (0, 180] degrees");
  sigma_ = deg(sigma_deg);
  nv_ = std::max(1, static_cast<int>(std::ceil(kPi / sigma_ - 1e-9)));
  nh_ = std::max(2, static_cast<int>(std::ceil(2 * kPi / sigma_ - 1e-9)));
  if (nh_ % 2) ++nh_;  // an even count, so every bin has a specular one (footnote 3)
  bins_ = static_cast<std::size_t>(nv_ * nh_);
  f_.assign(g.count() * bins_, 0);
  t_.assign(g.count() * bins_, 0);
  o_.assign(g.count() * bins_, 0);
}

int Descriptor::bin(const Vec3& dir) const {
  int vi = std::clamp(static_cast<int>(std::floor((elevation(dir) + 0.5 * kPi) / sigma_)), 0, nv_ - 1);
  int hi = std::clamp(static_cast<int>(std::floor((azimuth(dir) + kPi) / sigma_)), 0, nh_ - 1);
  return vi * nh_ + hi;
}

int Descriptor::specular(int b) const {
  int vi = b / nh_, hi = b % nh_;
  return (nv_ - 1 - vi) * nh_ + (hi + nh_ / 2) % nh_;
}

double Descriptor::cov(std::int64_t k, int b, double tau) const {
  int s = specular(b);
  if (static_cast<double>(T(k, b)) + static_cast<double>(T(k, s)) > tau) return static_cast<double>(O(k, b)) + O(k, s);
  return O(k, b);
}

void Descriptor::set_F(std::int64_t k, int b, std::uint32_t v) {
  std::uint32_t& f = F(k, b);
  if (v <= f) return;
  if (f == 0) ++f_count_;
  f_sum_ += v - f;
  f = v;
}

SensedScene::SensedScene(const std::vector<Vec3>& pts, const std::vector<Vec3>& nrm, double voxel,
                         const CameraModel& cam)
    : points(&pts), normals(&nrm), grid(VoxelGrid::around(pts, voxel, voxel)) {
  in_voxel.assign(grid.count(), {});
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto k = grid.locate(pts[i]);
    if (k >= 0) in_voxel[static_cast<std::size_t>(k)].push_back(static_cast<std::uint32_t>(i));
  }
  occupied.assign(grid.count(), 0);
  for (std::size_t k = 0; k < grid.count(); ++k)
    occupied[k] = static_cast<int>(in_voxel[k].size()) >= cam.occluder_points ? 1 : 0;
}

bool SensedScene::occluded(const Vec3& t, const Vec3& p) const {
  auto path = traverse(grid, t, p);
  auto own = grid.locate(p), cam = grid.locate(t);
  for (auto k : path) {
    if (k == own) return false;
    if (k != cam && occupied[static_cast<std::size_t>(k)]) return true;
  }
  return false;
}

template <class F>
void SensedScene::for_voxels_in_range(const CameraModel& cam, const Pose& h, F f) const {
  int r = static_cast<int>(std::ceil(cam.far / grid.size)) + 1;
  Vec3 q = (h.t - grid.origin) / grid.size;
  int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y())),
      cz = static_cast<int>(std::floor(q.z()));
  for (int z = std::max(0, cz - r); z <= std::min(grid.nz - 1, cz + r); ++z)
    for (int y = std::max(0, cy - r); y <= std::min(grid.ny - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(grid.nx - 1, cx + r); ++x) f(grid.index(x, y, z));
}

std::vector<std::int64_t> SensedScene::visible_voxels(const CameraModel& cam, const Pose& h) const {
  std::vector<std::int64_t> out;
  for_voxels_in_range(cam, h, [&](std::int64_t k) {
    if (in_view(cam, h, grid.centre(k))) out.push_back(k);
  });
  return out;
}

std::vector<std::uint32_t> SensedScene::visible_points(const CameraModel& cam, const Pose& h) const {
  std::vector<std::uint32_t> out;
  const double cos_eps = std::cos(deg(cam.incidence_deg));
  for_voxels_in_range(cam, h, [&](std::int64_t k) {
    for (auto i : in_voxel[static_cast<std::size_t>(k)]) {
      const Vec3& p = (*points)[i];
      if (!in_view(cam, h, p)) continue;
      const Vec3& n = (*normals)[i];
      // eq. (4): the angle between the normal and the direction to the
      // camera below epsilon (the paper writes x - t; the direction that
      // makes a front-facing point visible is t - x).
      if (n.squaredNorm() > 0 && n.dot(h.t - p) <= cos_eps * (h.t - p).norm()) continue;
      if (occluded(h.t, p)) continue;
      out.push_back(i);
    }
  });
  return out;
}

void observe(Descriptor& d, const SensedScene& s, const Pose& h, const std::vector<std::uint32_t>& visible_pts,
             const std::vector<std::int64_t>& visible_vox) {
  const VoxelGrid& g = s.grid;
  for (auto k : visible_vox) d.O(k, d.bin(h.t - g.centre(k)))++;
  // F: the points of each voxel seen now, by the voxel's bin.
  std::vector<std::pair<std::int64_t, std::uint32_t>> per_voxel;
  for (auto i : visible_pts) {
    auto k = g.locate((*s.points)[i]);
    if (k < 0) continue;
    if (!per_voxel.empty() && per_voxel.back().first == k)
      per_voxel.back().second++;
    else
      per_voxel.push_back({k, 1});
  }
  std::sort(per_voxel.begin(), per_voxel.end());
  for (std::size_t a = 0; a < per_voxel.size();) {
    std::size_t b = a;
    std::uint32_t n = 0;
    while (b < per_voxel.size() && per_voxel[b].first == per_voxel[a].first) n += per_voxel[b++].second;
    auto k = per_voxel[a].first;
    d.set_F(k, d.bin(h.t - g.centre(k)), n);
    a = b;
  }
  // T: voxels crossed completely by a ray to a point behind them.
  const auto cam_voxel = g.locate(h.t);
  for (auto i : visible_pts) {
    const Vec3& p = (*s.points)[i];
    auto own = g.locate(p);
    for (auto k : traverse(g, h.t, p)) {
      if (k == own) break;
      if (k == cam_voxel) continue;
      d.T(k, d.bin(h.t - g.centre(k)))++;
    }
  }
}

}  // namespace vp
