// Small random set-cover instances and their optima by enumeration: the
// oracle that solver tests compare against.
#pragma once
#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "instance/instance.hpp"
#include "solution/verify.hpp"

namespace vp {

// A random instance with n views over m faces; every face in >= 1 view.
inline Instance random_instance(std::mt19937& rng, int n, int m, bool unit) {
  Instance inst;
  std::vector<std::vector<FaceId>> sets(n);
  for (int i = 0; i < m; ++i) {
    int k = 1 + static_cast<int>(rng() % 3);
    for (int q = 0; q < k; ++q) sets[rng() % n].push_back(FaceId(i));
  }
  for (int j = 0; j < n; ++j) {
    std::sort(sets[j].begin(), sets[j].end());
    sets[j].erase(std::unique(sets[j].begin(), sets[j].end()), sets[j].end());
    inst.view_cost.push_back(unit ? 1.0 : 1.0 + static_cast<double>(rng() % 5));
    inst.set_faces.insert(inst.set_faces.end(), sets[j].begin(), sets[j].end());
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  for (int i = 0; i < m; ++i) inst.face_weight.push_back(0.5 + static_cast<double>(rng() % 10));
  inst.finalize("random");
  return inst;
}

inline double brute_force(const Instance& inst, double rcc) {
  const int n = static_cast<int>(inst.num_views());
  double best = std::numeric_limits<double>::infinity();
  const double need = rcc * inst.coverable_weight() * (1 - kCoverageTolerance);
  for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
    double cost = 0, cov = 0;
    std::vector<char> c(inst.num_faces(), 0);
    for (int j = 0; j < n; ++j)
      if (mask >> j & 1) {
        cost += inst.view_cost[j];
        for (FaceId f : inst.faces_of(ViewId(j)))
          if (!c[f.index()]++) cov += inst.face_weight[f.index()];
      }
    if (cov >= need) best = std::min(best, cost);
  }
  return best;
}

}  // namespace vp
