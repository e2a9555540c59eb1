// The independent verifier: recomputes coverage and objective of a solution
// from the instance alone, sharing no code with the solvers' bookkeeping.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "solution/solution.hpp"

namespace vp {

struct Verdict {
  bool ok = false;
  double objective = 0;  // recomputed sum of costs
  double coverage = 0;   // recomputed covered fraction of the coverable weight
  double covered_weight = 0;
  std::optional<double> certified_bound;  // what the bound certificate proves (rounded up for integral costs)
  std::string bound_note;                 // how the lower bound is proven (empty without a bound)
  std::vector<std::string> problems;      // empty when ok
};

// Relative tolerance on the coverage target: areas summed in another order
// differ in the last bits (docs/formats.md).
inline constexpr double kCoverageTolerance = 1e-9;

// The weight a cover must reach: rcc * coverable * (1 - tolerance); the
// target is met when the covered weight is at least that.
double required_weight(double coverable_weight, double rcc);
bool meets_target(double covered_weight, double coverable_weight, double rcc);

// The bound L(u) that multipliers u >= 0 (one per face) prove for target rcc
// (solution.hpp, BoundCertificate), before rounding. Any u gives a valid bound.
double lagrangian_bound(const Instance& inst, double rcc, const std::vector<double>& u);

// What u proves for an integer answer, the bound a verdict certifies: with
// integral costs L(u) rounded up, and at full cover the sum over the
// instance's independent components (views and faces joined by incidence)
// of each one's L_c(u) rounded up, which is at least as high: a cover pays
// an integral cost in every component. Each component may leave uncovered
// the whole instance's coverage slack (a cover may leave all of it in one).
// With fractional costs, L(u) itself.
double certified_bound(const Instance& inst, double rcc, const std::vector<double>& u);
// The same, given `lagrangian` = lagrangian_bound(inst, rcc, u) already
// computed (a pass over every nonzero less).
double certified_bound(const Instance& inst, double rcc, const std::vector<double>& u, double lagrangian);

// The answer, its bound, and every alternative answer (a problem of one is
// a problem of the file, named by the alternative).
Verdict verify(const Instance& inst, const Solution& sol);

// One alternative answer of `sol`, verified as an answer of its own (target,
// objective and coverage claims; no bound).
Verdict verify_alternative(const Instance& inst, const Solution& sol, const AlternativeAnswer& alt);

}  // namespace vp
