// The 2-D navigation map of a ground robot (Tamassia et al. §V-A): the scene
// projected onto the floor, keeping only geometry between a step height above
// the floor and a height limit, rasterised on a grid and dilated by the robot
// radius, so a cell is free exactly when a disc robot centred there clears
// every obstacle. Shared by the tours and the exploration stages.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "mesh/mesh.hpp"

namespace vp {

struct NavMapOptions {
  double cell = 0;           // metres a cell; 0 = bounding-box diagonal / 256
  double step = -1;          // obstacles start this far above the floor; <0 = 1 % of the scene height
  double height_limit = -1;  // ... and end at this height above the floor; <0 = the whole scene height
  double robot_radius = 0;   // dilation
};

class NavMap {
 public:
  // From a mesh: triangles are sampled densely and the samples in the band mark cells.
  NavMap(const TriMesh& mesh, const Aabb& area, const NavMapOptions& opt);
  // From a point cloud (z = elevation): points in the band mark cells. The floor
  // is given (e.g. a low percentile of the elevations).
  NavMap(const std::vector<Vec3>& points, double floor, double height, const Aabb& area, const NavMapOptions& opt);
  bool free(double x, double y) const;  // outside the map = not free
  bool occupied_cell(int ix, int iy) const { return dilated_[index(ix, iy)] != 0; }
  bool obstacle_cell(int ix, int iy) const { return raw_[index(ix, iy)] != 0; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell() const { return cell_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double floor() const { return floor_; }
  std::size_t occupied_cells() const;

 private:
  void init(const Aabb& area, double floor, double height, const NavMapOptions& opt);
  void mark(const Vec3& p);
  void dilate(double radius);
  double band_lo_ = 0, band_hi_ = 0;
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
  }
  int nx_ = 0, ny_ = 0;
  double cell_ = 1, x0_ = 0, y0_ = 0, floor_ = 0;
  std::vector<std::uint8_t> raw_, dilated_;
};

}  // namespace vp
