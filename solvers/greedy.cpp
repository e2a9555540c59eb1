// Chvatal's greedy for weighted set cover (V. Chvatal, "A greedy heuristic for
// the set-covering problem", Math. Oper. Res. 4(3), 1979): repeatedly take the
// view with the most uncovered weight per unit cost, until the rcc target is
// met; then drop redundant views. Gains only shrink as coverage grows
// (submodularity), so a lazy priority queue re-queues only stale top entries.
// Ties go to the lowest view id, so runs are deterministic. This is the
// "Purely Greedy" baseline of Kaba et al. 2017, Table 1.
#include <algorithm>
#include <cmath>
#include <queue>

#include "solvers/quantize.hpp"

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

std::vector<ViewId> greedy_order(const Instance& inst, double required, CoverState& s) {
  // Exact gains maintained by decrement: when a face becomes covered, every
  // view containing it loses its weight. Each face-view pair is touched once
  // per run, so the whole construction costs about two passes over the
  // nonzeros. The priority queue is lazy only in that entries whose stored
  // score no longer equals the current one are re-queued. (Minoux's lazy
  // re-evaluation from the faces was measured 3-4 x slower on the dense
  // view-planning instances: too many views' bounds stay above the best.)
  const std::size_t n = inst.num_views();
  // Quantized weights (solvers/quantize.hpp): exact sums, so ties and the
  // stopping test do not depend on the order of the decrements.
  const Quantized q(inst);
  // Nothing covered yet (the usual case): each view's whole weight, without
  // a coverage test per nonzero.
  const bool empty = s.order().empty();
  double covered = 0;
  if (!empty)
    for (std::size_t i = 0; i < inst.num_faces(); ++i)
      if (s.count(FaceId(static_cast<std::int32_t>(i))) > 0) covered += q.weight[i];
  const double target = q.required(required, inst.num_faces());
  // Gains are integers in quanta, so "nothing left to gain" is exactly 0.
  std::vector<double> gain(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    const auto faces = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    if (empty) {
      gain[j] = weight_sum(faces, q.weight);
    } else {
      double g = 0;  // a local: no store-to-load chain through gain[j]
      for (FaceId f : faces)
        if (s.count(f) == 0) g += q.weight[f.index()];
      gain[j] = g;
    }
  }
  struct Entry {
    double score;
    std::int32_t view;
    bool operator<(const Entry& o) const {  // max-heap on score, then min id
      if (score != o.score) return score < o.score;
      return view > o.view;
    }
  };
  std::vector<Entry> heap;
  for (std::size_t j = 0; j < n; ++j)
    if (!s.selected(ViewId(static_cast<std::int32_t>(j))) && gain[j] > 0)
      heap.push_back({gain[j] / inst.view_cost[j], static_cast<std::int32_t>(j)});
  std::priority_queue<Entry> pq(std::less<Entry>(), std::move(heap));
  while (covered < target && !pq.empty()) {
    Entry top = pq.top();
    pq.pop();
    const auto j = static_cast<std::size_t>(top.view);
    if (s.selected(ViewId(top.view)) || !(gain[j] > 0)) continue;
    double score = gain[j] / inst.view_cost[j];
    if (score != top.score) {
      pq.push({score, top.view});  // stale: re-queue with its current score
      continue;
    }
    ViewId v(top.view);
    covered += gain[j];  // exact: quantized sums
    for (FaceId f : inst.faces_of(v))
      if (s.count(f) == 0) {
        const double wf = q.weight[f.index()];
        for (ViewId w : inst.views_of(f)) gain[w.index()] -= wf;
      }
    s.select(v);
  }
  return s.order();
}

bool pruned_greedy(const Problem& p, CoverState& s, Progress& progress) {
  greedy_order(p.inst, p.required, s);
  if (s.covered() < p.required) return false;
  remove_redundant(s, p.required);
  progress.improved(s.cost(), "greedy");
  return true;
}

std::vector<ViewId> greedy_ordering(const Instance& inst, std::vector<ViewId> left) {
  CoverState s(inst);
  std::vector<ViewId> out;
  while (!left.empty()) {
    auto it = std::max_element(left.begin(), left.end(), [&](ViewId a, ViewId b) {
      double ga = s.gain(a) / inst.view_cost[a.index()], gb = s.gain(b) / inst.view_cost[b.index()];
      return ga < gb || (ga == gb && a > b);
    });
    s.select(*it);
    out.push_back(*it);
    left.erase(it);
  }
  return out;
}

bool integral_costs(const Instance& inst) {
  return std::all_of(inst.view_cost.begin(), inst.view_cost.end(), [](double c) { return c == std::floor(c); });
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
