// Geometry vocabulary: Eigen vectors; z is "up" everywhere in vpbench
// (terrain heights, hemisphere views, ground maps).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vp {
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Vec3 centre() const { return 0.5 * (lo + hi); }
  double diagonal() const { return (hi - lo).norm(); }
};
}  // namespace vp
