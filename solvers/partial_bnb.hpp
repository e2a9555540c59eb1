// "Is there a cover of at most k views at partial cover?" decided by a
// depth-first branch and bound on the views, for equal view costs (exact's
// method `bnb`). The question of the SAT search, for the coverage knapsack
// that a clause set cannot state: uncovered weight at most B = coverable - R.
//
// A Lagrangian tree search in the manner of Beasley's for set covering
// (Beasley 1987, "An algorithm for set covering problem", EJOR 31), with a
// branch for faces left uncovered. Branching: take the uncovered face f that
// the fewest free views see; either one of them covers f (one branch per
// view, the earlier ones excluded), or none does and f stays uncovered (all
// excluded). Each selection is enumerated once.
// Pruning, each a valid relaxation of the remaining question:
//  - the Lagrangian bound of multipliers u (the root LP's duals), restricted
//    to the faces still open, with reduced-cost fixing of the free views
//    (a view whose selection would lift the bound above k is excluded);
//    at the nodes of depth at most `BnbOptions::subgradient_depth` the
//    multipliers are first re-optimised for the node's own question by a
//    few subgradient steps from the parent's (Beasley 1987, section 3, does
//    so at every node), and the node's subtree inherits them;
//  - dead weight: faces with no selected and no free view stay uncovered;
//    more than B of them ends the branch.
// With `workers` > 1 the subtrees below the first levels are searched by
// that many threads (TBB); the answer is the single thread's (the first
// cover in depth-first order), and neither it nor the node count depends on
// the threads' timing.
// Tried and not kept (at most 5 % fewer nodes on knot and bunny sphere:100
// at rcc 0.99, slower per node): a packing bound on faces with disjoint free
// views, multipliers u + mu * area maximised over mu, the critical weight of
// faces left with a single free view, and the marginal bound of coverage
// (covered weight plus the k - |chosen| largest gains of free views, with
// the views it excludes) (docs/performance.md, "Exact solver").
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "solvers/solver.hpp"

namespace vp {

struct BnbAnswer {
  enum class Kind { Cover, None, Stopped } kind = Kind::Stopped;
  std::vector<ViewId> cover;  // Kind::Cover: at most k views meeting p.required
  std::int64_t nodes = 0;
};

struct BnbOptions {
  int workers = 1;
  // Nodes at most this deep re-optimise their multipliers (0: the root's
  // multipliers throughout); `subgradient_steps` steps at each.
  int subgradient_depth = 0;
  int subgradient_steps = 30;
};

// `excluded`: views no cover of at most k views contains (reduced-cost
// fixing), left out of the search.
// `u`: multipliers by face (the root LP's duals) for the Lagrangian bound
// at each node; empty for none (and then none are re-optimised).
BnbAnswer partial_cover_bnb(const Problem& p, int k, const std::vector<ViewId>& excluded, const std::vector<double>& u,
                            const Termination& term, Progress& progress, const BnbOptions& options = {});

}  // namespace vp
