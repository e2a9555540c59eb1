#include "tours/nav_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vp {

void NavMap::init(const Aabb& area, double floor, double height, const NavMapOptions& opt) {
  floor_ = floor;
  height = std::max(height, 1e-9);
  const Vec3 ext = area.hi - area.lo;
  cell_ = opt.cell > 0 ? opt.cell : std::max(ext.norm() / 256.0, 1e-9);
  x0_ = area.lo.x();
  y0_ = area.lo.y();
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  if (static_cast<double>(nx_) * ny_ > 1e8)
    throw std::invalid_argument("navigation map: more than 1e8 cells; use a larger cell");
  raw_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  band_lo_ = floor_ + (opt.step >= 0 ? opt.step : 0.01 * height);
  band_hi_ = floor_ + (opt.height_limit >= 0 ? opt.height_limit : height + 1);
}

void NavMap::mark(const Vec3& p) {
  if (p.z() < band_lo_ || p.z() > band_hi_) return;
  int ix = static_cast<int>(std::floor((p.x() - x0_) / cell_));
  int iy = static_cast<int>(std::floor((p.y() - y0_) / cell_));
  if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) raw_[index(ix, iy)] = 1;
}

// Dilation by the robot radius (a disc of cells).
void NavMap::dilate(double radius) {
  dilated_ = raw_;
  int r = static_cast<int>(std::ceil(radius / cell_));
  if (r <= 0) return;
  std::vector<std::pair<int, int>> disc;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (dx * dx + dy * dy <= r * r) disc.emplace_back(dx, dy);
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      if (!raw_[index(ix, iy)]) continue;
      for (auto [dx, dy] : disc) {
        int x = ix + dx, y = iy + dy;
        if (x >= 0 && y >= 0 && x < nx_ && y < ny_) dilated_[index(x, y)] = 1;
      }
    }
}

NavMap::NavMap(const TriMesh& mesh, const Aabb& area, const NavMapOptions& opt) {
  Aabb mb = mesh.bounds();
  init(area, mb.lo.z(), mb.hi.z() - mb.lo.z(), opt);
  // Each triangle is sampled on a barycentric lattice fine enough that no
  // sample is farther than half a cell from its neighbours.
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    double zmin = std::min({a.z(), b.z(), c.z()}), zmax = std::max({a.z(), b.z(), c.z()});
    if (zmax < band_lo_ || zmin > band_hi_) continue;
    double longest = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
    int steps = std::max(1, static_cast<int>(std::ceil(2.0 * longest / cell_)));
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; j <= steps - i; ++j) {
        double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
        mark(a + u * (b - a) + v * (c - a));
      }
  }
  dilate(opt.robot_radius);
}

NavMap::NavMap(const std::vector<Vec3>& points, double floor, double height, const Aabb& area,
               const NavMapOptions& opt) {
  init(area, floor, height, opt);
  for (const auto& p : points) mark(p);
  dilate(opt.robot_radius);
}

bool NavMap::free(double x, double y) const {
  int ix = static_cast<int>(std::floor((x - x0_) / cell_));
  int iy = static_cast<int>(std::floor((y - y0_) / cell_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  return dilated_[index(ix, iy)] == 0;
}

std::size_t NavMap::occupied_cells() const {
  return static_cast<std::size_t>(std::count(dilated_.begin(), dilated_.end(), std::uint8_t{1}));
}

}  // namespace vp
