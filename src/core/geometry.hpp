// Geometry vocabulary: Eigen vectors. z is "up" for the embedded scenes,
// terrain heights and ground maps; a mesh with another up axis names it to
// the view generators and renders (`--up`, views.hpp `with_up_axis`).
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
