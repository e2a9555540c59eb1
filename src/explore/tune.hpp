// The paper's tuning phase, automated (Tamassia et al. §V-B: A, B, C of eq. 9
// tuned with a single robot on one scene, then held fixed): NLopt's BOBYQA, a
// derivative-free bound-constrained optimiser, maximises the observed fraction
// of a one-robot coordinated run at the travel budget over log10 A, B, C.
#pragma once
#include <nlohmann/json.hpp>

#include "explore/explorer.hpp"

namespace vp {

struct TuneOptions {
  int max_evaluations = 30;
  double log_range = 3;   // each log10 weight within +-log_range of its start
  bool verbose = false;
};

nlohmann::json tune_utility(const ExploreScene& scene, const ExploreSettings& start, const TuneOptions& opt);

}  // namespace vp
