#include "tours/nav_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vp {

NavMap::NavMap(const TriMesh& mesh, const Aabb& area, const NavMapOptions& opt) {
  Aabb mb = mesh.bounds();
  floor_ = mb.lo.z();
  const double height = std::max(mb.hi.z() - mb.lo.z(), 1e-9);
  const Vec3 ext = area.hi - area.lo;
  cell_ = opt.cell > 0 ? opt.cell : std::max(ext.norm() / 256.0, 1e-9);
  x0_ = area.lo.x();
  y0_ = area.lo.y();
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  if (static_cast<double>(nx_) * ny_ > 1e8) throw std::invalid_argument("navigation map: more than 1e8 cells; use a larger cell");
  raw_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  const double lo = floor_ + (opt.step >= 0 ? opt.step : 0.01 * height);
  const double hi = floor_ + (opt.height_limit >= 0 ? opt.height_limit : height + 1);
  // Each triangle is sampled on a barycentric lattice fine enough that no
  // sample is farther than half a cell from its neighbours; samples inside the
  // height band mark their cell.
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    double zmin = std::min({a.z(), b.z(), c.z()}), zmax = std::max({a.z(), b.z(), c.z()});
    if (zmax < lo || zmin > hi) continue;
    double longest = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
    int steps = std::max(1, static_cast<int>(std::ceil(2.0 * longest / cell_)));
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; j <= steps - i; ++j) {
        double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
        Vec3 p = a + u * (b - a) + v * (c - a);
        if (p.z() < lo || p.z() > hi) continue;
        int ix = static_cast<int>(std::floor((p.x() - x0_) / cell_));
        int iy = static_cast<int>(std::floor((p.y() - y0_) / cell_));
        if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) raw_[index(ix, iy)] = 1;
      }
  }
  // Dilation by the robot radius (a disc of cells).
  dilated_ = raw_;
  int r = static_cast<int>(std::ceil(opt.robot_radius / cell_));
  if (r > 0) {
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
