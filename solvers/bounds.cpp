// Helpers for the lower bounds solvers report (solvers/solvers.hpp).
#include <algorithm>
#include <cmath>

#include "solution/verify.hpp"
#include "solvers/solvers.hpp"

namespace vp {

bool integral_costs(const Instance& inst) {
  return std::all_of(inst.view_cost.begin(), inst.view_cost.end(), [](double c) { return c == std::floor(c); });
}

std::string proof_beyond(const Instance& inst, double rcc, const std::vector<double>& multipliers, double bound,
                         const std::string& method) {
  if (multipliers.size() != inst.num_faces()) return method;
  double certified = lagrangian_bound(inst, rcc, multipliers);
  if (integral_costs(inst)) certified = std::ceil(certified - 1e-6);
  return bound > certified + 1e-9 * std::max(1.0, std::abs(certified)) ? method : "";
}

std::vector<ViewId> excluded_by_reduced_cost(const Instance& inst, double rcc, const std::vector<double>& u,
                                             double limit) {
  std::vector<ViewId> out;
  if (u.size() != inst.num_faces()) return out;
  const double base = lagrangian_bound(inst, rcc, u);
  const bool integral = integral_costs(inst);
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    double reduced = inst.view_cost[j];
    for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) reduced -= u[f.index()];
    double with_j = base + std::max(0.0, reduced);
    if (integral) with_j = std::ceil(with_j - 1e-6);
    if (with_j > limit + 1e-9 * std::max(1.0, std::abs(limit))) out.push_back(ViewId(static_cast<std::int32_t>(j)));
  }
  return out;
}

}  // namespace vp
