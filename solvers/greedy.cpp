// Chvatal's greedy for weighted set cover (V. Chvatal, "A greedy heuristic for
// the set-covering problem", Math. Oper. Res. 4(3), 1979): repeatedly take the
// view with the most uncovered weight per unit cost, until the rcc target is
// met; then drop redundant views. Gains only shrink as coverage grows
// (submodularity), so a lazy priority queue re-evaluates only the top entry.
// Ties go to the lowest view id, so runs are deterministic. This is the
// "Purely Greedy" baseline of Kaba et al. 2017, Table 1.
#include <queue>

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

std::vector<ViewId> greedy_order(const Instance& inst, double required, CoverState& s) {
  struct Entry {
    double score;
    std::int32_t view;
    bool operator<(const Entry& o) const {  // max-heap on score, then min id
      if (score != o.score) return score < o.score;
      return view > o.view;
    }
  };
  std::priority_queue<Entry> pq;
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    ViewId v(static_cast<std::int32_t>(j));
    if (s.selected(v)) continue;
    double g = s.gain(v);
    if (g > 0) pq.push({g / inst.view_cost[j], v.value()});
  }
  while (s.covered() < required && !pq.empty()) {
    Entry top = pq.top();
    pq.pop();
    ViewId v(top.view);
    double score = s.gain(v) / inst.view_cost[v.index()];
    if (score <= 0) continue;
    if (score < top.score && !pq.empty() && Entry{score, top.view} < pq.top()) {
      pq.push({score, top.view});  // stale: re-queue with its current score
      continue;
    }
    s.select(v);
  }
  return s.order();
}

namespace {
class Greedy final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination&, Progress& progress) override {
    CoverState s(p.inst);
    greedy_order(p.inst, p.required, s);
    SolverResult r;
    if (s.covered() < p.required) {
      r.status = SolveStatus::Infeasible;
      return r;
    }
    if (params.get_bool("prune")) remove_redundant(s, p.required);
    r.selected = s.order();
    r.status = SolveStatus::Feasible;
    progress.improved(s.cost(), "greedy");
    return r;
  }
};
}  // namespace

SolverEntry greedy_entry() {
  SolverInfo info{"greedy",
                  "Chvatal greedy: most uncovered weight per unit cost, lazy priority queue, then redundant views "
                  "removed",
                  "Chvatal 1979; the Purely Greedy baseline of Kaba et al. 2017",
                  {{"prune", ParamType::Bool, "true", 0, 1, "remove redundant views after construction"}},
                  {}};
  return {info, [] { return std::make_unique<Greedy>(); }};
}

}  // namespace vp
