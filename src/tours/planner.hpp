// Collision-free paths between view positions with OMPL. The one translation
// unit that includes OMPL (its headers are slow to compile).
//
// aerial: R^3 inside the padded bounding box; a state is valid when its
//   clearance from the mesh (Embree point query) is at least the safety radius
//   and it is not inside a closed solid; motions are checked every half radius.
// ground: SE(2) on the navigation map (NavMap); a state is valid on a free
//   cell; lengths count the x-y distance only (a disc robot turns in place).
//
// A query first tries the straight segment. Otherwise, with a roadmap planner
// (prm, prmstar: the default) the roadmap grown so far is searched (Dijkstra)
// after connecting both ends to their nearest roadmap vertices; the roadmap is
// grown by a fixed number of samples and the search retried when they do not
// connect, so it is reused across all queries. OMPL's PRM::solve checks for a
// solution in a second thread, which makes the roadmap depend on timing; this
// search on the grown roadmap keeps results a function of the seed. With a
// tree planner (rrtconnect, rrtstar) each query is solved anew within an
// iteration budget. Paths are shortened by OMPL's PathSimplifier.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "tours/nav_map.hpp"
#include "visibility/ray_scene.hpp"

namespace vp {

enum class TourSpace { Aerial, Ground };
TourSpace parse_tour_space(const std::string& s);
std::string to_string(TourSpace s);

struct PlannerSettings {
  TourSpace space = TourSpace::Aerial;
  std::string planner = "prmstar";     // prmstar, prm, rrtconnect, rrtstar
  double safety_radius = 0;            // aerial clearance / ground robot radius (scene units)
  Aabb bounds;                         // the space's bounds (z ignored for ground)
  std::size_t roadmap_samples = 1500;  // per growth round of a roadmap planner
  int growth_rounds = 4;               // before a pair is declared unconnected
  std::size_t tree_iterations = 20000;
  double query_time = 2.0;  // seconds: a cap per query (tree planners, simplification)
  std::uint32_t seed = 1;
  NavMapOptions nav;  // ground only
};

struct PlannedPath {
  bool found = false;
  bool straight = false;
  double length = 0;
  std::vector<Vec3> states;  // from start to goal (ground: z = the view's height)
};

class PathPlanner {
 public:
  // `scene` must outlive the planner. Re-seeds OMPL's seed generator, so a
  // planner's paths depend on its seed only, not on earlier planners.
  PathPlanner(const RayScene& scene, const PlannerSettings& s);
  // Ground robots on a given map (e.g. projected from a point cloud); the
  // map's floor is the paths' z.
  PathPlanner(std::shared_ptr<const NavMap> map, const PlannerSettings& s);
  ~PathPlanner();
  PathPlanner(const PathPlanner&) = delete;
  PathPlanner& operator=(const PathPlanner&) = delete;

  bool valid(const Vec3& p) const;
  bool motion_valid(const Vec3& a, const Vec3& b) const;
  PlannedPath plan(const Vec3& a, const Vec3& b);
  std::size_t roadmap_vertices() const;
  const NavMap* nav_map() const;

 private:
  void init();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vp
