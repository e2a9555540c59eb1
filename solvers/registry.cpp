// The solver registry: adding a solver is one file plus one line here.
#include "solvers/solvers.hpp"

namespace vp {

const std::vector<SolverEntry>& solver_registry() {
  static const std::vector<SolverEntry> registry = {
      greedy_entry(),    lambda_greedy_entry(), alternating_lambda_entry(), ilp_cbc_entry(),
      exact_entry(),     lp_ipopt_entry(),      lagrangian_entry(),         local_search_entry(),
      annealing_entry(), rl_sarsa_entry(),      rl_watkins_q_entry(),       rl_td_entry(),
  };
  return registry;
}

}  // namespace vp
