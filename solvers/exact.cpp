// The exact solver: the optimum with its proof, or else the best cover found
// and a lower bound, both verified (anytime: a run ended by its time limit
// returns what it has). On the reduced instance (solvers/reduce.hpp: merged and
// dominated rows, dominated columns, independent components), in three steps:
//  1. Pruned greedy for a first cover, and (methods sat, bnb) a certified lower
//     bound: the LP relaxation by Clp's dual simplex, whose row duals are the
//     multipliers of the bound certificate (solution.hpp) that `vpbench
//     verify` re-evaluates (where Clp does not finish in half the time, the
//     subgradient multipliers of the lagrangian solver instead); CBC (method
//     cbc) computes the same LP at its root and certifies its bound with
//     those duals.
//  2. (methods sat, bnb, and partial cover) A better cover by row-weighting local
//     search (RWLS, Gao, Weise & Li 2015) for a share of the time, or until it
//     meets the LP bound.
//     Reduced-cost fixing: a view whose Lagrangian bound with x_j = 1
//     exceeds the cost asked for is excluded from that question.
//  3. The proof, by `method`:
//     - sat (every cost equal): linear search from below on the
//       number of views with a CDCL SAT solver (CaDiCaL; Biere et al.
//       2020). Clauses: one per row, "some view that sees face i is chosen";
//       the count of chosen views by Sinz's sequential counter (Sinz 2005,
//       "Towards an optimal CNF encoding of Boolean cardinality constraints").
//       "At most k views?" is asked with the counter's output k+1 false
//       (a fresh solver for each k), for k = LB, LB+1, ...: each UNSAT proves the
//       bound k+1, and the first SAT answer is an optimal cover (the
//       lower-bounding linear search of SAT-based MaxSAT solvers). The
//       unit-cost set cover is a minimum hitting set, for which core-guided
//       and implicit-hitting-set MaxSAT methods are the state of the art
//       (Davies & Bacchus 2011; Morgado et al. 2014); on the rows of a view
//       planning instance (every row a short clause of the views that see one
//       face) CDCL on the direct encoding refutes k directly.
//       At partial cover the coverage knapsack over real face areas is not a
//       clause set: the rows are replaced by clauses learnt from the covers
//       that miss the target (uncovered_groups below), a complete but slowly
//       converging refinement.
//     - bnb (every cost equal): the same linear search, each "at most k
//       views?" decided by a depth-first branch and bound on the views
//       (solvers/partial_bnb.hpp) whose bound at every node is the
//       Lagrangian bound of the root LP's duals, with reduced-cost fixing:
//       the coverage knapsack is checked exactly, so this is the method for
//       partial cover (auto takes it there).
//     - cbc: CBC's branch and cut (ilp-cbc) from the best cover; for weighted
//       costs, where a cardinality does not express the objective. There the
//       proof is CBC's, with the LP bound as the certificate.
#include <cadical.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <span>

#include "core/error.hpp"
#include "solution/verify.hpp"
#include "solvers/cover_model.hpp"
#include "solvers/coverage.hpp"
#include "solvers/partial_bnb.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {

// CaDiCaL polls this between its steps: the run's deadline or Ctrl-C end the
// search (the answer is then "unknown").
class Deadline final : public CaDiCaL::Terminator {
 public:
  Deadline(const Termination& term, Progress& progress, std::string asking)
      : term_(term), progress_(progress), asking_(std::move(asking)) {}
  bool terminate() override {
    progress_.heartbeat(asking_);
    return term_.stop();
  }

 private:
  const Termination& term_;
  Progress& progress_;
  std::string asking_;
};

// Clauses "some view of this list is chosen" and a sequential counter over
// the n views up to `width`: register s(i, c) (c = 1..width) is implied true
// when at least c of the first i views are chosen, so "s(n, k+1) false"
// allows at most k.
class CardinalitySat {
 public:
  CardinalitySat(int n, int width) : n_(n), width_(std::max(1, width)) {
    for (int i = 1; i <= n_; ++i) {
      clause({-x(i - 1), reg(i, 1)});
      if (i == 1) {
        for (int c = 2; c <= width_; ++c) clause({-reg(1, c)});
        continue;
      }
      clause({-reg(i - 1, 1), reg(i, 1)});
      for (int c = 2; c <= width_; ++c) {
        clause({-x(i - 1), -reg(i - 1, c - 1), reg(i, c)});
        clause({-reg(i - 1, c), reg(i, c)});
      }
    }
  }

  void add_row(std::span<const ViewId> views) {
    for (ViewId v : views) sat_.add(x(v.value()));
    sat_.add(0);
  }
  void exclude(ViewId v) { clause({-x(v.value())}); }
  // At most k views from now on (k < width: the counter's output k+1 false).
  void at_most(int k) {
    if (k < width_) clause({-reg(n_, k + 1)});
    bound_ = k;
  }

  // Satisfiable? 10 yes (cover: the chosen views), 20 no, 0 stopped.
  int solve(const Termination& term, Progress& progress, std::vector<ViewId>& cover) {
    Deadline deadline(term, progress, fmt::format("SAT: a cover of at most {} views?", bound_));
    sat_.connect_terminator(&deadline);
    const int res = sat_.solve();
    sat_.disconnect_terminator();
    if (res == 10) {
      cover.clear();
      for (int j = 0; j < n_; ++j)
        if (sat_.val(x(j)) > 0) cover.push_back(ViewId(j));
    }
    return res;
  }

 private:
  int x(int j) const { return j + 1; }
  int reg(int i, int c) const { return n_ + (i - 1) * width_ + c; }
  void clause(std::initializer_list<int> lits) {
    for (int l : lits) sat_.add(l);
    sat_.add(0);
  }
  int n_, width_, bound_ = 0;
  CaDiCaL::Solver sat_;
};

// Partial cover (Tamassia-style area targets): a cover X that misses the
// target leaves uncovered faces U(X) of weight above the budget B = coverable
// weight - R. Any group G of faces heavier than B contains a face that every
// feasible cover sees (else more than B stays uncovered), so "some view that
// sees a face of G is chosen" is a valid clause, and X breaks it when G lies
// in U(X). Groups are grown greedily inside U(X), disjoint, each from the
// face fewest views see, by the face adding the fewest new views: short
// clauses. This is counterexample-guided abstraction refinement of the
// coverage knapsack (the implicit-hitting-set scheme of Davies & Bacchus
// 2011 with these groups as cores). Returns no group when X meets the target.
std::vector<std::vector<ViewId>> uncovered_groups(const Problem& p, const std::vector<ViewId>& cover) {
  const Instance& inst = p.inst;
  CoverState s(inst);
  for (ViewId v : cover) s.select(v);
  if (s.covered() >= p.required) return {};
  const double budget = inst.coverable_weight() - p.required;
  const std::size_t words = (inst.num_views() + 63) / 64;
  std::vector<std::int32_t> pool;
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (inst.coverable(FaceId(static_cast<std::int32_t>(i))) && s.count(FaceId(static_cast<std::int32_t>(i))) == 0)
      pool.push_back(static_cast<std::int32_t>(i));
  std::vector<std::uint64_t> bits(pool.size() * words, 0);
  for (std::size_t k = 0; k < pool.size(); ++k)
    for (ViewId v : inst.views_of(FaceId(pool[k])))
      bits[k * words + v.index() / 64] |= std::uint64_t(1) << (v.index() % 64);
  double pool_weight = 0;
  for (auto f : pool) pool_weight += inst.face_weight[f];
  std::vector<char> used(pool.size(), 0);
  std::vector<std::vector<ViewId>> groups;
  while (pool_weight > budget) {
    std::vector<std::uint64_t> views(words, 0);
    auto new_views = [&](std::size_t k) {
      int c = 0;
      for (std::size_t w = 0; w < words; ++w) c += std::popcount(bits[k * words + w] & ~views[w]);
      return c;
    };
    double weight = 0;
    while (weight <= budget) {
      std::size_t pick = pool.size();
      int fewest = std::numeric_limits<int>::max();
      for (std::size_t k = 0; k < pool.size(); ++k) {
        if (used[k]) continue;
        const int c = new_views(k);
        if (c < fewest || (c == fewest && inst.face_weight[pool[k]] > inst.face_weight[pool[pick]])) {
          fewest = c;
          pick = k;
        }
      }
      if (pick == pool.size()) break;
      used[pick] = 1;
      weight += inst.face_weight[pool[pick]];
      pool_weight -= inst.face_weight[pool[pick]];
      for (std::size_t w = 0; w < words; ++w) views[w] |= bits[pick * words + w];
    }
    if (weight <= budget) break;
    std::vector<ViewId> clause;
    for (std::size_t j = 0; j < inst.num_views(); ++j)
      if ((views[j / 64] >> (j % 64)) & 1) clause.push_back(ViewId(static_cast<std::int32_t>(j)));
    groups.push_back(std::move(clause));
  }
  return groups;
}

bool equal_costs(const Instance& inst) {
  return std::all_of(inst.view_cost.begin(), inst.view_cost.end(), [&](double c) { return c == inst.view_cost[0]; });
}

class Exact final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress) override {
    SolverResult r;
    const std::string method = choose_method(p, params.get_string("method"));
    r.extra["method"] = method;
    CoverState best(p.inst);
    if (!pruned_greedy(p, best, progress)) return infeasible(std::move(r));
    // The LP's duals certify the bound that the SAT search starts from; CBC
    // solves the same LP at its root and hands over its duals itself.
    const double lb = method != "cbc" ? root_bound(p, term, progress, r) : 0;
    // The SAT search needs a good cover first, since each k below it is a
    // question to refute; at partial cover RWLS finds better covers than
    // CBC's heuristics. At full cover with weighted costs CBC's own
    // heuristics suffice (OR-Library: proofs in a fraction of a second).
    if ((method != "cbc" || p.rcc < 1.0) && best.cost() > lb + 1e-9)
      local_search(p, params.get_real("warm_share"), lb, term, progress, best);
    if (method == "cbc") return with_cbc(p, params, term, progress, best, std::move(r));
    if (method == "bnb")
      return with_bnb(p,
                      {.workers = static_cast<int>(params.get_int("threads")),
                       .subgradient_depth = static_cast<int>(params.get_int("node_subgradient"))},
                      term, progress, best, lb, std::move(r));
    return with_sat(p, term, progress, best, lb, std::move(r));
  }

 private:
  static std::string choose_method(const Problem& p, const std::string& method) {
    const bool sat_applies = equal_costs(p.inst);
    // At partial cover the SAT search refines its clauses slowly and CBC's
    // LP-based tree is weaker than the branch and bound (docs/performance.md,
    // "Exact solver"), so auto takes bnb there.
    if (method == "auto") return !sat_applies ? "cbc" : p.rcc >= 1.0 ? "sat" : "bnb";
    if ((method == "sat" || method == "bnb") && !sat_applies)
      throw InputError("", "", fmt::format("--param method={} needs equal view costs (use cbc or auto)", method));
    if (method != "sat" && method != "cbc" && method != "bnb")
      throw InputError("", "", fmt::format("--param method={}: expected auto, sat, bnb or cbc", method));
    return method;
  }

  // The root's multipliers into r (their bound returned, rounded up for
  // integral costs): the LP's duals by Clp in at most half the time left;
  // where Clp does not finish (the partial-cover LP of a large instance),
  // the subgradient multipliers of the `lagrangian` solver in a tenth of it,
  // a weaker bound but one that the searches can prune with.
  static double root_bound(const Problem& p, const Termination& term, Progress& progress, SolverResult& r) {
    const Termination lp_term(0.5 * term.remaining(), -1, -1, term.external());
    std::string source;
    if (const std::optional<LpBound> lp = lp_bound(p.inst, p.rcc, lp_term, &progress, &r.warnings)) {
      r.multipliers = lp->multipliers;
      r.extra["lp_objective"] = lp->value;
      source = fmt::format("LP relaxation {:.6g} (Clp)", lp->value);
    } else if (!term.stop()) {
      const Termination sub(std::max(0.01, 0.1 * term.remaining()), term.iteration_limit(), -1, term.external());
      const SolverEntry& lag = find_solver("lagrangian");
      Progress quiet(sub, false);
      r.multipliers = lag.make()->solve(p, ParamSet::parse(lag.info, {}), sub, quiet).multipliers;
      source = "Lagrangian multipliers (subgradient; Clp's LP did not finish)";
    }
    if (r.multipliers.empty()) return 0;
    double lb = lagrangian_bound(p.inst, p.rcc, r.multipliers);
    if (integral_costs(p.inst)) lb = std::ceil(lb - 1e-6);
    progress.bound(lb, source);
    return lb;
  }

  // RWLS for `share` of the time left, or until it reaches the bound `lb`;
  // `best` is left holding the better cover.
  static void local_search(const Problem& p, double share, double lb, const Termination& term, Progress& progress,
                           CoverState& best) {
    if (share <= 0) return;
    // The run's iteration limit bounds it too: runs bounded by iterations are
    // reproducible (solve --reproducible).
    Termination warm(std::max(0.01, share * term.remaining()), term.iteration_limit(), lb, term.external());
    const SolverEntry& ls = find_solver("local-search");
    Progress quiet(warm, false);
    const SolverResult found = ls.make()->solve(p, ParamSet::parse(ls.info, {}), warm, quiet);
    CoverState s(p.inst);
    for (ViewId v : found.selected) s.select(v);
    if (s.covered() >= p.required && s.cost() < best.cost()) {
      best.clear();
      for (ViewId v : found.selected) best.select(v);
      progress.improved(best.cost(), "local search (RWLS)");
    }
  }

  static SolverResult with_cbc(const Problem& p, const ParamSet& params, const Termination& term, Progress& progress,
                               const CoverState& best, SolverResult r) {
    SolverResult cbc = branch_and_cut(p, best, static_cast<int>(params.get_int("threads")), 0, term, progress);
    cbc.extra.update(r.extra);
    if (cbc.multipliers.empty()) cbc.multipliers = std::move(r.multipliers);
    if (cbc.lower_bound)
      cbc.bound_proof = proof_beyond(p.inst, p.rcc, cbc.multipliers, *cbc.lower_bound, "branch-and-cut (CBC)");
    return cbc;
  }

  // Linear search from below as in with_sat, each "at most k views?"
  // answered by the branch and bound of solvers/partial_bnb.hpp.
  static SolverResult with_bnb(const Problem& p, const BnbOptions& options, const Termination& term, Progress& progress,
                               const CoverState& best, double lb, SolverResult r) {
    const double unit = p.inst.view_cost.empty() ? 1.0 : p.inst.view_cost[0];
    const int upper = static_cast<int>(std::llround(best.cost() / unit));
    int k = std::max(1, static_cast<int>(std::ceil(lb / unit - 1e-9)));
    std::vector<ViewId> answer = best.order();
    bool proven = k >= upper;
    std::int64_t nodes = 0;
    while (!proven && k < upper && !term.stop()) {
      const auto excluded = excluded_by_reduced_cost(p.inst, p.rcc, r.multipliers, k * unit);
      const BnbAnswer a = partial_cover_bnb(p, k, excluded, r.multipliers, term, progress, options);
      nodes += a.nodes;
      if (a.kind == BnbAnswer::Kind::None) {
        ++k;
        progress.bound(k * unit, fmt::format("branch and bound: no cover of {} views ({} nodes, {} excluded by "
                                             "reduced cost)",
                                             k - 1, a.nodes, excluded.size()));
        r.bound_proof = "branch and bound";
        proven = k >= upper;
      } else if (a.kind == BnbAnswer::Kind::Cover) {
        answer = greedy_ordering(p.inst, a.cover);
        progress.improved(static_cast<double>(answer.size()) * unit, fmt::format("branch and bound: {} views", k));
        proven = true;
      } else {
        break;
      }
    }
    r.extra["bnb_nodes"] = nodes;
    return answered(p, term, answer, proven, k * unit, "branch and bound", std::move(r));
  }

  // The result of a linear search from below that stopped at "at most k
  // views?" (k_cost = k times the unit cost), having `answer` as its best
  // cover. A bound only with what proves it: the optimum, a refutation by
  // `search`, or the LP's multipliers (k is then their rounded bound).
  static SolverResult answered(const Problem& p, const Termination& term, const std::vector<ViewId>& answer,
                               bool proven, double k_cost, const std::string& search, SolverResult r) {
    const double unit = p.inst.view_cost.empty() ? 1.0 : p.inst.view_cost[0];
    const double cost = static_cast<double>(answer.size()) * unit;
    r.selected = answer;
    if (proven || !r.bound_proof.empty() || !r.multipliers.empty())
      r.lower_bound = proven ? cost : std::min(cost, k_cost);
    if (proven && r.bound_proof.empty()) r.bound_proof = proof_beyond(p.inst, p.rcc, r.multipliers, cost, search);
    r.status = proven ? SolveStatus::Optimal : term.timed_out() ? SolveStatus::TimeLimit : SolveStatus::Feasible;
    return r;
  }

  static SolverResult with_sat(const Problem& p, const Termination& term, Progress& progress, const CoverState& best,
                               double lb, SolverResult r) {
    const double unit = p.inst.view_cost.empty() ? 1.0 : p.inst.view_cost[0];
    const int n = static_cast<int>(p.inst.num_views());
    const int upper = static_cast<int>(std::llround(best.cost() / unit));
    int k = std::max(1, static_cast<int>(std::ceil(lb / unit - 1e-9)));
    std::vector<ViewId> answer = best.order();
    bool proven = k >= upper;
    const bool partial = p.rcc < 1.0;
    std::vector<std::vector<ViewId>> groups;  // partial cover: the clauses learnt so far, valid for every k
    std::vector<ViewId> cover;
    int calls = 0;
    while (!proven && k < upper && !term.stop()) {
      // A fresh solver for each k, its counter only k + 1 wide with the
      // bound as a unit clause: faster than one incremental solver asked
      // under assumptions (docs/performance.md, "exact").
      CardinalitySat sat(n, k + 1);
      if (!partial)
        for (std::size_t i = 0; i < p.inst.num_faces(); ++i)
          sat.add_row(p.inst.views_of(FaceId(static_cast<std::int32_t>(i))));
      for (const auto& g : groups) sat.add_row(g);
      const auto excluded = excluded_by_reduced_cost(p.inst, p.rcc, r.multipliers, k * unit);
      for (ViewId v : excluded) sat.exclude(v);
      sat.at_most(k);
      int res = 0;
      for (;;) {
        res = sat.solve(term, progress, cover);
        ++calls;
        if (res != 10 || !partial) break;
        auto found = uncovered_groups(p, cover);
        if (found.empty()) break;  // the cover meets the target
        for (auto& g : found) {
          sat.add_row(g);
          groups.push_back(std::move(g));
        }
      }
      if (res == 20) {
        ++k;
        progress.bound(k * unit,
                       fmt::format("SAT: no cover of {} views ({} excluded by reduced cost{})", k - 1, excluded.size(),
                                   partial ? fmt::format(", {} uncovered-area clauses", groups.size()) : ""));
        r.bound_proof = "sat (CaDiCaL)";
        proven = k >= upper;
      } else if (res == 10) {
        answer = greedy_ordering(p.inst, cover);
        progress.improved(static_cast<double>(answer.size()) * unit, fmt::format("SAT: a cover of {} views", k));
        proven = true;
      } else {
        break;
      }
    }
    r.extra["sat_clauses_learnt"] = groups.size();
    r.extra["sat_calls"] = calls;
    return answered(p, term, answer, proven, k * unit, "sat (CaDiCaL)", std::move(r));
  }
};
}  // namespace

SolverEntry exact_entry() {
  SolverInfo info{
      "exact",
      "proves the optimum or returns its best cover with a certified bound: local-search upper bound, LP "
      "lower bound (Clp, dual certificate), then a linear search on the view count, each count refuted by "
      "SAT (CaDiCaL; unit costs, full cover) or a Lagrangian branch and bound (unit costs, partial "
      "cover), or CBC branch and cut (weighted costs)",
      "Sinz 2005 (sequential counter); Biere et al. 2020 (CaDiCaL); Beasley 1987 (Lagrangian tree "
      "search); Gao, Weise & Li 2015 (RWLS); COIN-OR Clp/CBC",
      {{"method", ParamType::String, "auto", 0, 0,
        "auto (equal costs: sat at rcc 1, bnb below; else cbc), sat, bnb (both equal costs), or cbc"},
       {"warm_share", ParamType::Real, "0.05", 0, 0.9,
        "methods sat and bnb, and partial cover: share of the time for the local-search cover before the "
        "proof"},
       {"threads", ParamType::Int, "1", 1, 64, "CBC threads (method cbc), branch-and-bound workers (method bnb)"},
       {"node_subgradient", ParamType::Int, "2", 0, 64,
        "method bnb: nodes at most this deep re-optimise the multipliers by subgradient steps (Beasley "
        "1987 does so at every node; 0 keeps the root LP's duals throughout)"}},
      {.proves_optimality = true, .lower_bound = true, .anytime = true, .reduces = true}};
  return {info, [] { return std::make_unique<Exact>(); }};
}

}  // namespace vp
