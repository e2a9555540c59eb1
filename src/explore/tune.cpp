#include "explore/tune.hpp"

#include <fmt/format.h>
#include <nlopt.hpp>

#include <cmath>

namespace vp {

nlohmann::json tune_utility(const ExploreScene& scene, const ExploreSettings& start, const TuneOptions& opt) {
  // Only the ratios B/A and C/A change the argmax of eq. (9), so A stays 1
  // and the search is over log10 B/A and log10 C/A.
  std::vector<double> x0{std::log10(start.B / start.A), std::log10(start.C / start.A)};
  nlopt::opt solver(nlopt::LN_SBPLX, 2);
  std::vector<double> lo(2), hi(2);
  for (int k = 0; k < 2; ++k) {
    lo[static_cast<std::size_t>(k)] = x0[static_cast<std::size_t>(k)] - opt.log_range;
    hi[static_cast<std::size_t>(k)] = x0[static_cast<std::size_t>(k)] + opt.log_range;
  }
  solver.set_lower_bounds(lo);
  solver.set_upper_bounds(hi);
  solver.set_maxeval(opt.max_evaluations);
  solver.set_initial_step(0.3);
  struct State {
    const ExploreScene* scene;
    ExploreSettings s;
    int evaluations = 0;
    double best = -1;
    std::vector<double> best_x;
    nlohmann::json trace = nlohmann::json::array();
    bool verbose;
  } st{&scene, start, 0, -1, x0, nlohmann::json::array(), opt.verbose};
  solver.set_max_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto* st = static_cast<State*>(data);
        ExploreSettings s = st->s;
        s.A = 1;
        s.B = std::pow(10.0, x[0]);
        s.C = std::pow(10.0, x[1]);
        double f = explore(*st->scene, s, Strategy::Coordinated, 1).observed_fraction;
        ++st->evaluations;
        st->trace.push_back({{"A", s.A}, {"B", s.B}, {"C", s.C}, {"observed_fraction", f}});
        if (st->verbose)
          fmt::print(stderr, "tune-utility: [{}] A={:.4g} B={:.4g} C={:.4g}: observed {:.4f}\n", st->evaluations, s.A,
                     s.B, s.C, f);
        if (f > st->best) {
          st->best = f;
          st->best_x = x;
        }
        return f;
      },
      &st);
  std::vector<double> x = x0;
  double fx = 0;
  std::string result;
  try {
    result = std::to_string(static_cast<int>(solver.optimize(x, fx)));
  } catch (const nlopt::roundoff_limited&) {
    result = "roundoff_limited";
  }
  return {{"format", "vpbench-utility/1"},
          {"A", 1.0},
          {"B", std::pow(10.0, st.best_x[0])},
          {"C", std::pow(10.0, st.best_x[1])},
          {"observed_fraction", st.best},
          {"evaluations", st.evaluations},
          {"algorithm", "NLopt LN_SBPLX on log10(B/A), log10(C/A), A = 1"},
          {"nlopt_result", result},
          {"source", scene.source},
          {"budget_m", start.budget_m},
          {"seed", start.seed},
          {"start", {{"A", start.A}, {"B", start.B}, {"C", start.C}}},
          {"trace", st.trace}};
}

}  // namespace vp
