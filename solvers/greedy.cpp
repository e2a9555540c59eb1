// Chvatal's greedy for weighted set cover (V. Chvatal, "A greedy heuristic for
// the set-covering problem", Math. Oper. Res. 4(3), 1979): repeatedly take the
// view with the most uncovered weight per unit cost, until the rcc target is
// met; then drop redundant views. Gains only shrink as coverage grows
// (submodularity), so a lazy priority queue re-queues only stale top entries.
// Ties go to the lowest view id, so runs are deterministic. This is the
// "Purely Greedy" baseline of Kaba et al. 2017, Table 1.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <span>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "solvers/quantize.hpp"

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"
#include "solvers/thread_sums.hpp"

namespace vp {

namespace {
// Whether the next view is found by scanning every gain rather than by a lazy
// heap: when covering a whole view reaches about as many face-view pairs as
// there are views (mean set size x mean face degree >= views), nearly every
// gain changes at every pick and the heap re-queues its stale entries by the
// hundred (the knot, scpnre1); where coverings are sparse the heap wins
// (scp41, scpa1, rail507 with 63 009 columns): docs/performance.md.
bool scan_for_next(const Instance& inst) {
  const double n = static_cast<double>(inst.num_views()), m = static_cast<double>(inst.num_faces());
  const double nnz = static_cast<double>(inst.nnz());
  return n > 0 && m > 0 && (nnz / n) * (nnz / m) >= n;
}
}  // namespace

namespace {

// One greedy construction. Exact gains are maintained by decrement: when a
// face becomes covered, every view containing it loses its weight. Each
// face-view pair is touched once per run, so the whole construction costs
// about two passes over the nonzeros, read through the instance's 16-bit
// lists where the ids fit (half the memory traffic). (Minoux's lazy
// re-evaluation from the faces, and one from view bitsets, were measured
// slower on the dense view-planning instances: too many views' bounds stay
// above the best; docs/performance.md.)
class GreedyRun {
 public:
  GreedyRun(const Instance& inst, double required, const CoverState& s)
      : inst_(inst),
        q_(inst),
        n_(inst.num_views()),
        m_(inst.num_faces()),
        empty_(s.order().empty()),
        count_(empty_ ? std::vector<int>(m_, 0) : s.counts()),
        target_(static_cast<std::int64_t>(q_.required(required, m_))),
        // On large instances the passes run on all cores (integer sums: the
        // same result for any thread count). The 2^18-nonzero threshold is a
        // guess, not a measurement (docs/performance.md, greedy).
        parts_(inst.nnz() >= (std::size_t{1} << 18)
                   ? static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()))
                   : 1),
        degree_(m_ > 0 ? static_cast<double>(inst.nnz()) / static_cast<double>(m_) : 0.0),
        gain_(n_, 0),
        scan_(scan_for_next(inst)) {
    if (!empty_)
      for (std::size_t i = 0; i < m_; ++i)
        if (count_[i] > 0) covered_ += static_cast<std::int64_t>(q_.weight[i]);
    initial_gains();
    if (!scan_) {
      std::vector<Entry> heap;
      for (std::size_t j = 0; j < n_; ++j)
        if (!s.selected(ViewId(static_cast<std::int32_t>(j))) && gain_[j] > 0)
          heap.push_back({score(j), static_cast<std::int32_t>(j)});
      pq_ = std::priority_queue<Entry>(std::less<Entry>(), std::move(heap));
    }
  }

  // Picks views until the target is met or nothing gains; hands the picks
  // and the cover counts to s (CoverState::adopt).
  void run(CoverState& s) {
    std::vector<ViewId> chosen;
    while (covered_ < target_) {
      const std::size_t j = next();
      if (j == n_) break;
      const ViewId v(static_cast<std::int32_t>(j));
      covered_ += gain_[j];
      chosen.push_back(v);
      if (covered_ >= target_) break;  // the last view's gains would never be read
      take(v);
    }
    if (!chosen.empty() && covered_ >= target_)  // the last pick was not covered: count its faces
      inst_.visit_faces_of(chosen.back(), [&](auto faces) {
        for (auto f : faces) ++count_[index_of(f)];
      });
    s.adopt(chosen, std::move(count_));
  }

 private:
  struct Entry {
    double score;
    std::int32_t view;
    bool operator<(const Entry& o) const {  // max-heap on score, then min id
      if (score != o.score) return score < o.score;
      return view > o.view;
    }
  };

  double score(std::size_t j) const { return static_cast<double>(gain_[j]) / inst_.view_cost[j]; }

  // Gains are integers in quanta (solvers/quantize.hpp), so "nothing left
  // to gain" is exactly 0, and ties and the stopping test do not depend on
  // the order of the decrements.
  void initial_gains() {
    auto gains = [&](std::size_t j) {
      gain_[j] = inst_.visit_faces_of(ViewId(static_cast<std::int32_t>(j)), [&](auto faces) {
        if (empty_)  // nothing covered yet (the usual case): no coverage test per nonzero
          return static_cast<std::int64_t>(weight_sum(faces, q_.weight));
        std::int64_t g = 0;
        for (auto f : faces)
          if (count_[index_of(f)] == 0) g += static_cast<std::int64_t>(q_.weight[index_of(f)]);
        return g;
      });
    };
    if (parts_ > 1)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_, 8), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t j = r.begin(); j != r.end(); ++j) gains(j);
      });
    else
      for (std::size_t j = 0; j < n_; ++j) gains(j);
  }

  // The next view: the best score, ties to the lowest id, by a scan of
  // every gain or by the lazy heap; n when no view gains anything.
  std::size_t next() {
    std::size_t best = n_;
    if (scan_) {
      double top = 0;
      for (std::size_t j = 0; j < n_; ++j)
        if (gain_[j] > 0 && (best == n_ || score(j) > top)) {
          top = score(j);
          best = j;
        }
      return best;  // a selected view has no gain left, so it is never found again
    }
    while (!pq_.empty()) {
      const Entry e = pq_.top();
      pq_.pop();
      const auto j = static_cast<std::size_t>(e.view);
      if (gain_[j] <= 0) continue;  // a chosen view has nothing left to gain
      if (score(j) == e.score) return j;
      pq_.push({score(j), e.view});  // stale: re-queue with its current score
    }
    return best;
  }

  // Covering faces adds sign x weight to acc[view] for every view that sees
  // a newly covered one (the inner loop unrolled).
  template <class Faces>
  void cover(Faces faces, std::int64_t* acc, std::int64_t sign) {
    for (auto id : faces) {
      const std::size_t f = index_of(id);
      if (count_[f]++ > 0) continue;
      const auto wf = sign * static_cast<std::int64_t>(q_.weight[f]);
      inst_.visit_views_of(FaceId(static_cast<std::int32_t>(f)), [&](auto views) {
#pragma GCC unroll 8
        for (auto w : views) acc[index_of(w)] += wf;
      });
    }
  }

  // The picked view's faces become covered. A large selection is split into
  // four slices of its faces per core (distinct, so the slices' cover counts
  // never collide), summed by thread (solvers/thread_sums.hpp). That costs
  // one pass over the gains per core, so a selection is split only when its
  // face-view pairs (estimated from the mean degree) outnumber those passes
  // 8 to 1 and are 4 096 or more: splitting every selection made greedy
  // slower on rail507, whose 63 009 columns each cover a few rows.
  void take(ViewId v) {
    const double pairs = static_cast<double>(inst_.faces_of(v).size()) * degree_;
    inst_.visit_faces_of(v, [&](auto faces) {
      if (parts_ > 1 && pairs >= 4096.0 && pairs >= 8.0 * static_cast<double>(n_ * parts_)) {
        split_.run(faces.size(), 4 * parts_, n_, gain_.data(),
                   [&](std::size_t a, std::size_t e, std::int64_t* acc) { cover(faces.subspan(a, e - a), acc, -1); });
      } else {
        cover(faces, gain_.data(), -1);
      }
    });
  }

  const Instance& inst_;
  const QuantizedWeights q_;
  const std::size_t n_, m_;
  const bool empty_;
  // Cover counts by face, as CoverState keeps them: the coverings read every
  // face of a pick but the last anyway, so they count them too.
  std::vector<int> count_;
  std::int64_t covered_ = 0;
  const std::int64_t target_;
  const std::size_t parts_;
  const double degree_;
  std::vector<std::int64_t> gain_;
  const bool scan_;
  std::priority_queue<Entry> pq_;
  ThreadSums split_;  // a large covering's per-thread sums
};

}  // namespace

std::vector<ViewId> greedy_order(const Instance& inst, double required, CoverState& s) {
  GreedyRun(inst, required, s).run(s);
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

namespace {
class Greedy final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet& params, const Termination&, Progress& progress) override {
    CoverState s(p.inst);
    greedy_order(p.inst, p.required, s);
    SolverResult r;
    if (s.covered() < p.required) return infeasible(std::move(r));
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
