// The directional visual coverage descriptor (Tamassia et al. §III): a voxel
// grid over the point cloud; per voxel k and direction bin (vi, hi) the
// counters F (most points observed at once), T (complete penetrations by
// camera-to-point rays) and O (observations), with the camera visibility model
// of eq. (1)-(6).
//
// Conventions (the paper's are ambiguous, so fixed here): the direction of an
// observation is the one from the voxel centre towards the camera, t - v_k
// (eq. 10); hi indexes its azimuth atan2(y, x) in [-180, 180) and vi its
// elevation atan2(z, |xy|) in [-90, 90], both in steps of sigma (eq. 8; the
// paper calls the first "pitch" and the second "yaw"); the specular bin
// (eq. 12) is the opposite direction. Occlusion for a point cloud, which the
// paper leaves open: a point is hidden when the 3-D DDA walk from the camera
// meets an occupied voxel (at least `occluder_points` points) before the
// point's own voxel.
#pragma once
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"

namespace vp {

struct VoxelGrid {
  Vec3 origin = Vec3::Zero();
  double size = 1;
  int nx = 1, ny = 1, nz = 1;
  static VoxelGrid around(const std::vector<Vec3>& pts, double size, double margin);
  std::size_t count() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  }
  std::int64_t index(int x, int y, int z) const { return (static_cast<std::int64_t>(z) * ny + y) * nx + x; }
  std::int64_t locate(const Vec3& p) const;  // -1 outside
  Vec3 centre(std::int64_t k) const;
  void coords(std::int64_t k, int& x, int& y, int& z) const;
};

// Voxels a segment a -> b passes through, in order (Amanatides & Woo 3-D DDA),
// from a's voxel to b's, clipped to the grid.
std::vector<std::int64_t> traverse(const VoxelGrid& g, const Vec3& a, const Vec3& b);

struct CameraModel {
  double fov_deg = 90;        // eq. (1), on both angles
  double near = 1;            // eq. (3), delta_min
  double far = 30;            // eq. (2), delta_max
  double incidence_deg = 70;  // eq. (4), epsilon
  int occluder_points = 3;    // voxels with this many points block rays
};

// A pose h = (t, tilt, yaw) (eq. 7): tilt is the elevation of the optical
// axis, yaw its azimuth, radians.
struct Pose {
  Vec3 t = Vec3::Zero();
  double tilt = 0, yaw = 0;
};

double ang_delta(double a, double b);  // angular distance in [0, pi]

// eq. (1)-(3): the field-of-view box and the range limits, for a point or a voxel centre.
bool in_view(const CameraModel& cam, const Pose& h, const Vec3& x);

class Descriptor {
 public:
  Descriptor(const VoxelGrid& g, double sigma_deg);
  int bins() const { return nv_ * nh_; }
  int bin(const Vec3& dir) const;  // eq. (8) on a direction
  int specular(int b) const;       // eq. (12)
  std::uint32_t& F(std::int64_t k, int b) {
    return f_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  std::uint32_t& T(std::int64_t k, int b) {
    return t_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  std::uint32_t& O(std::int64_t k, int b) {
    return o_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  std::uint32_t F(std::int64_t k, int b) const {
    return f_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  std::uint32_t T(std::int64_t k, int b) const {
    return t_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  std::uint32_t O(std::int64_t k, int b) const {
    return o_[static_cast<std::size_t>(k) * bins_ + static_cast<std::size_t>(b)];
  }
  // eq. (13): observations from the front, plus from the back when the voxel
  // is transparent (penetrations front + back > tau).
  double cov(std::int64_t k, int b, double tau) const;
  // mu_occ of eq. (15): the mean of the strictly positive F entries so far.
  double mu_occ() const { return f_count_ ? static_cast<double>(f_sum_) / static_cast<double>(f_count_) : 0.0; }
  void set_F(std::int64_t k, int b, std::uint32_t v);
  const VoxelGrid& grid() const { return g_; }

 private:
  const VoxelGrid& g_;
  int nv_, nh_;
  std::size_t bins_;
  double sigma_;
  std::vector<std::uint32_t> f_, t_, o_;
  std::uint64_t f_sum_ = 0, f_count_ = 0;
};

// The scene as the robots sense it: points bucketed by voxel, occupancy.
struct SensedScene {
  const std::vector<Vec3>* points = nullptr;
  const std::vector<Vec3>* normals = nullptr;
  VoxelGrid grid;
  std::vector<std::vector<std::uint32_t>> in_voxel;  // point ids by voxel
  std::vector<std::uint8_t> occupied;                // >= occluder_points points

  SensedScene(const std::vector<Vec3>& pts, const std::vector<Vec3>& nrm, double voxel, const CameraModel& cam);
  // eq. (5) with occlusion: the points observed from h.
  std::vector<std::uint32_t> visible_points(const CameraModel& cam, const Pose& h) const;
  // eq. (6): the voxels whose centre passes eq. (1)-(3).
  std::vector<std::int64_t> visible_voxels(const CameraModel& cam, const Pose& h) const;
  bool occluded(const Vec3& t, const Vec3& p) const;

 private:
  // Calls f(k) for every voxel k within the camera's range of h (a box of
  // far / voxel size voxels each side): the candidates of eq. (5) and (6).
  template <class F>
  void for_voxels_in_range(const CameraModel& cam, const Pose& h, F f) const;
};

// The descriptor update of one observation from h (§III-C): O for every
// visible voxel, F = max(F, points seen in the voxel now), T for the voxels
// each camera-to-point ray crosses completely before reaching the point.
void observe(Descriptor& d, const SensedScene& s, const Pose& h, const std::vector<std::uint32_t>& visible_pts,
             const std::vector<std::int64_t>& visible_vox);

}  // namespace vp
