// The one Embree BVH of a mesh, built once and shared by extraction, view
// filtering, rendering and (later) path validity checks. Only src/visibility
// and the stages after it include Embree; solvers never do.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/geometry.hpp"
#include "mesh/mesh.hpp"

namespace vp {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit
  double tfar;
};

struct Hit {
  std::int32_t face;
  double t;
};

class RayScene {
 public:
  explicit RayScene(const TriMesh& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  // Self-intersection epsilon, scaled to the scene (1e-5 of its diagonal).
  double epsilon() const { return eps_; }
  const TriMesh& mesh() const { return mesh_; }
  const FaceGeometry& faces() const { return geom_; }
  bool closed() const { return closed_; }

  // Batched occlusion: blocked[i] = 1 when something lies on rays[i] in (0, tfar).
  // Single: Embree's stream of single rays (rtcOccluded1M, incoherent).
  // Packet: packets of 16 consecutive rays traced together (rtcOccluded16,
  // coherent); fast when consecutive rays are close in direction, which the
  // caller arranges (extraction sorts a view's rays by image tile).
  enum class Cast { Single, Packet };
  void occluded(const std::vector<Ray>& rays, std::vector<std::uint8_t>& blocked, Cast cast = Cast::Single) const;
  void intersect(const std::vector<Ray>& rays, std::vector<Hit>& hits) const;  // face -1 = miss
  std::optional<Hit> intersect1(const Vec3& origin, const Vec3& dir, double tfar) const;

  // Distance from p to the nearest surface point (Embree point query), capped
  // at max_radius.
  double distance_to_surface(const Vec3& p, double max_radius) const;
  // Inside the solid: only decidable for closed meshes (returns false
  // otherwise); majority of 3 rays whose first hit is a back face.
  bool inside(const Vec3& p) const;

 private:
  void occluded_packets(const std::vector<Ray>& rays, std::vector<std::uint8_t>& blocked) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  const TriMesh& mesh_;
  FaceGeometry geom_;
  double eps_;
  bool closed_;
};

}  // namespace vp
