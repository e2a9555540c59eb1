// Registry entries of each solver family (one file each) and the constructive
// building blocks that other solvers reuse (greedy completion, the lambda-greedy
// next-best-view step of Kaba Alg. 1).
#pragma once
#include <optional>

#include "solvers/coverage.hpp"
#include "solvers/solver.hpp"

namespace vp {

SolverEntry greedy_entry();
SolverEntry lambda_greedy_entry();
SolverEntry alternating_lambda_entry();
SolverEntry ilp_cbc_entry();
SolverEntry lp_ipopt_entry();
SolverEntry annealing_entry();
SolverEntry lagrangian_entry();
SolverEntry local_search_entry();
SolverEntry exact_entry();
SolverEntry rl_sarsa_entry();
SolverEntry rl_watkins_q_entry();
SolverEntry rl_td_entry();

// The parameter nbv0=greedy|paper of the solvers built on NBV(lambda) (Kaba
// Alg. 1): whether NBV(0) is Chvatal's greedy step or keeps Alg. 1's
// restriction to views overlapping the covered submesh; and its reading
// (true = paper), InputError on another value.
ParamSpec nbv0_param();
bool nbv0_is_paper(const ParamSet& params);

// Greedy completion of a partial state `s` until `required` weight is covered
// (no pruning); returns the selection order.
std::vector<ViewId> greedy_order(const Instance& inst, double required, CoverState& s);

// The start of every improvement heuristic: greedy, pruned, reported to
// `progress`. Returns false (and leaves `s` partial) when the target cannot be met.
bool pruned_greedy(const Problem& p, CoverState& s, Progress& progress);

// `views` in the order greedy would pick them (most new weight per cost first,
// ties by id): the selection order recorded for solvers that find a set.
std::vector<ViewId> greedy_ordering(const Instance& inst, std::vector<ViewId> views);

// The LP relaxation by Clp's dual simplex before term's deadline: its value and the
// row duals as Lagrangian multipliers by face (solution.hpp); nullopt when Clp
// did not finish.
struct LpBound {
  double value = 0;
  std::vector<double> multipliers;
};
// A Clp process that died and was run again is said in `warnings`.
std::optional<LpBound> lp_bound(const Instance& inst, double rcc, const Termination& term, Progress* progress = nullptr,
                                std::vector<std::string>* warnings = nullptr);

// Reduced-cost fixing: the views that no cover of cost <= limit contains.
// With x_j fixed to 1 the Lagrangian bound of multipliers u becomes
// L(u) + max(0, c_j - sum_{i in S_j} u_i) (solution.hpp); a view whose bound
// then exceeds `limit` (rounded up for integral costs) is excluded.
std::vector<ViewId> excluded_by_reduced_cost(const Instance& inst, double rcc, const std::vector<double>& u,
                                             double limit);

// CBC's branch and cut on the cover model (solvers/cover_model.hpp), started
// from the feasible cover `start` (kept when CBC finds nothing better), in a
// child process under the deadline; the root LP's duals certify its bound.
SolverResult branch_and_cut(const Problem& p, const CoverState& start, int threads, int log, const Termination& term,
                            Progress& progress);

// All costs integral: then any lower bound may be rounded up.
bool integral_costs(const Instance& inst);

// `method` when `bound` exceeds what the multipliers certify (L(u), rounded
// up for integral costs; nothing without multipliers), else "": the value of
// SolverResult::bound_proof for a bound found by a search.
std::string proof_beyond(const Instance& inst, double rcc, const std::vector<double>& multipliers, double bound,
                         const std::string& method);

}  // namespace vp
