#include "solution/verify.hpp"

#include <fmt/format.h>

#include <cmath>

namespace vp {

bool meets_target(double covered, double coverable, double rcc) {
  return covered >= rcc * coverable * (1.0 - kCoverageTolerance);
}

Verdict verify(const Instance& inst, const Solution& sol) {
  Verdict v;
  auto problem = [&](std::string s) { v.problems.push_back(std::move(s)); };
  if (sol.instance_fingerprint != inst.fingerprint())
    problem(fmt::format("solution belongs to another instance (fingerprint {} , instance has {})",
                        sol.instance_fingerprint, inst.fingerprint()));
  if (!(sol.rcc > 0 && sol.rcc <= 1)) problem(fmt::format("rcc {} outside (0, 1]", sol.rcc));
  std::vector<char> chosen(inst.num_views(), 0), covered(inst.num_faces(), 0);
  for (ViewId j : sol.selected) {
    if (j.value() < 0 || j.index() >= inst.num_views()) {
      problem(fmt::format("unknown view {} (instance has {} views)", j.value(), inst.num_views()));
      continue;
    }
    if (chosen[j.index()]) {
      problem(fmt::format("view {} selected twice", j.value()));
      continue;
    }
    chosen[j.index()] = 1;
    v.objective += inst.view_cost[j.index()];
    for (FaceId f : inst.faces_of(j)) covered[f.index()] = 1;
  }
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (covered[i]) v.covered_weight += inst.face_weight[i];
  v.coverage = inst.coverable_weight() > 0 ? v.covered_weight / inst.coverable_weight() : 1.0;
  bool feasible_status = sol.status == SolveStatus::Optimal || sol.status == SolveStatus::Feasible ||
                         sol.status == SolveStatus::TimeLimit;
  if (feasible_status && !sol.selected.empty()) {
    if (!meets_target(v.covered_weight, inst.coverable_weight(), sol.rcc))
      problem(fmt::format("coverage {:.9f} misses the target rcc {}", v.coverage, sol.rcc));
    if (std::abs(v.objective - sol.objective) > 1e-9 * std::max(1.0, std::abs(v.objective)))
      problem(fmt::format("objective {} recorded, {} recomputed", sol.objective, v.objective));
    if (std::abs(v.coverage - sol.coverage) > 1e-6)
      problem(fmt::format("coverage {} recorded, {} recomputed", sol.coverage, v.coverage));
    if (sol.lower_bound && *sol.lower_bound > v.objective * (1 + 1e-9) + 1e-9)
      problem(fmt::format("lower bound {} exceeds the objective {}", *sol.lower_bound, v.objective));
  } else if (feasible_status) {
    if (!(inst.coverable_weight() == 0)) problem("status claims a solution but no view is selected");
  } else {
    problem(fmt::format("status is {}: no solution to verify", to_string(sol.status)));
  }
  v.ok = v.problems.empty();
  return v;
}

}  // namespace vp
