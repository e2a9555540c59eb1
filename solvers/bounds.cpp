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

}  // namespace vp
