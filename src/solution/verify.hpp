// The independent verifier: recomputes coverage and objective of a solution
// from the instance alone, sharing no code with the solvers' bookkeeping.
#pragma once
#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "solution/solution.hpp"

namespace vp {

struct Verdict {
  bool ok = false;
  double objective = 0;       // recomputed sum of costs
  double coverage = 0;        // recomputed covered fraction of the coverable weight
  double covered_weight = 0;
  std::vector<std::string> problems;  // empty when ok
};

// Relative tolerance on the coverage target: areas summed in another order
// differ in the last bits (docs/formats.md).
inline constexpr double kCoverageTolerance = 1e-9;

// The target is met when covered >= rcc * coverable * (1 - tolerance).
bool meets_target(double covered_weight, double coverable_weight, double rcc);

Verdict verify(const Instance& inst, const Solution& sol);

}  // namespace vp
