// The paper's tuning phase, automated (Tamassia et al. §V-B: A, B, C of eq. 9
// tuned with a single robot on one scene, then held fixed). Only B/A and C/A
// change which pose maximises eq. (9), so A = 1 and NLopt's Sbplx (Subplex, a
// derivative-free simplex method robust to the piecewise-constant, noisy
// objective; BOBYQA's quadratic models stalled on it) maximises the observed
// fraction of a one-robot run at the travel budget over log10 B and log10 C.
#pragma once
#include <nlohmann/json.hpp>

#include "explore/explorer.hpp"

namespace vp {

struct TuneOptions {
  int max_evaluations = 30;
  double log_range = 2;  // each log10 weight within +-log_range of its start
  bool verbose = false;
};

nlohmann::json tune_utility(const ExploreScene& scene, const ExploreSettings& start, const TuneOptions& opt);

}  // namespace vp
