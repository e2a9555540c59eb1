// The offline pipeline on the exploration scene, for the comparison neither
// paper makes: candidate ground poses (a lattice over the drivable map x the
// yaws and tilts the explorer uses) -> a set-cover instance (points = elements
// of weight 1, poses = sets, eq. 1-5 with occlusion) -> a solver from the
// registry (greedy by default) -> visit order for K robots (tours/order.hpp on
// straight-line distances) -> driven along OMPL ground paths until each robot's
// budget runs out, scored with the same observed fraction.
#pragma once
#include <string>

#include "explore/explorer.hpp"

namespace vp {

struct OfflineReport {
  std::size_t candidates = 0, nonzeros = 0, selected = 0;
  std::string solver;
};

ExploreResult offline_plan(const ExploreScene& scene, const ExploreSettings& s, int robots,
                           const std::string& solver = "greedy", double lattice_m = 8.0,
                           OfflineReport* report = nullptr);

}  // namespace vp
