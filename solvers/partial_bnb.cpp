#include "solvers/partial_bnb.hpp"

#include <fmt/format.h>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>

namespace vp {

namespace {

// What the searches of one question share across worker threads: the
// question, the heartbeat (one thread prints at a time), the node count, and
// the first subtree, in depth-first order, known to hold a cover.
struct Shared {
  const Problem& p;
  const int k;
  const Termination& term;
  Progress& progress;
  const BnbOptions& options;
  std::mutex beat;
  std::atomic<std::int64_t> nodes{0};
  std::atomic<std::size_t> first_cover{std::numeric_limits<std::size_t>::max()};
};

// A subtree of the search: the views selected on its path from the root,
// every view excluded there (words of a bitset), its depth, and the
// multipliers its path re-optimised (empty: the root's).
struct Subtree {
  std::vector<int> chosen;
  std::vector<std::uint64_t> excluded;
  int depth = 0;
  std::vector<double> u;
};

struct SubtreeAnswer {
  int res = -1;  // as Search::node
  std::vector<int> cover;
  std::int64_t nodes = 0;
};

// Count: the type of the per-row counts of free and selected views, at most
// the number of views (16 bits where that fits: the counts are the arrays
// the search reads most, and half their size is measurably faster,
// docs/performance.md "Exact solver").
template <class Count>
class Search {
 public:
  Search(Shared& sh, const std::vector<double>& u)
      : sh_(sh), p_(sh.p), k_(sh.k), term_(sh.term), n_(static_cast<int>(p_.inst.num_views())), words_((n_ + 63) / 64) {
    build_rows(u);
    root_u_ = u_;
    reoptimise_ = !u.empty() && sh.options.subgradient_depth > 0;
    budget_ = p_.inst.coverable_weight() - p_.required;
    excluded_.assign(words_, 0);
    selected_.assign(words_, 0);
  }

  std::int64_t nodes() const { return nodes_; }

  BnbAnswer run(const std::vector<ViewId>& excluded) {
    for (ViewId v : excluded) exclude(v.value());
    BnbAnswer a;
    const int res = dead_ > slack_budget() ? 0 : node();
    a.nodes = nodes_;
    a.kind = res == 1 ? BnbAnswer::Kind::Cover : res == 0 ? BnbAnswer::Kind::None : BnbAnswer::Kind::Stopped;
    if (res == 1)
      for (int j : chosen_) a.cover.push_back(ViewId(j));
    return a;
  }

  // The subtrees at `depth` below the root (and nodes above it that already
  // cover enough), in depth-first order, into `out`; -1 when stopped.
  int collect(const std::vector<ViewId>& excluded, int depth, std::vector<Subtree>& out) {
    for (ViewId v : excluded) exclude(v.index());
    frontier_ = depth;
    frontier_out_ = &out;
    const int res = dead_ > slack_budget() ? 0 : node();
    frontier_out_ = nullptr;
    for (ViewId v : excluded) unexclude(v.index());
    return res;
  }

  // Subtree number `index` searched; it gives up (-1) when the clock stops
  // it or when an earlier subtree is known to hold a cover. After a cover
  // the search is left in the cover's state: the caller discards it.
  SubtreeAnswer search(const Subtree& t, std::size_t index) {
    index_ = index;
    const std::int64_t before = nodes_;
    if (reoptimise_) {
      u_ = t.u.empty() ? root_u_ : t.u;
      rescore();
    }
    depth_ = t.depth;
    for (int j : t.chosen) select(j);
    std::vector<int> excluded;
    for (int j = 0; j < n_; ++j)
      if ((t.excluded[j / 64] >> (j % 64) & 1) && is_free(j)) {
        exclude(j);
        excluded.push_back(j);
      }
    SubtreeAnswer a;
    a.res = node();
    a.nodes = nodes_ - before;
    if (a.res == 1) {
      a.cover = chosen_;
      return a;
    }
    for (int j : excluded) unexclude(j);
    for (auto it = t.chosen.rbegin(); it != t.chosen.rend(); ++it) unselect(*it);
    return a;
  }

 private:
  void build_rows(const std::vector<double>& u) {
    const Instance& inst = p_.inst;
    const double unit = inst.view_cost.empty() ? 1.0 : inst.view_cost[0];
    view_rows_.resize(n_);
    score_.assign(n_, 0.0);
    for (std::size_t i = 0; i < inst.num_faces(); ++i) {
      const FaceId f(static_cast<std::int32_t>(i));
      if (!inst.coverable(f) || inst.face_weight[i] <= 0) continue;
      const int r = static_cast<int>(weight_.size());
      weight_.push_back(inst.face_weight[i]);
      bits_.resize(bits_.size() + words_, 0);
      for (ViewId v : inst.views_of(f)) {
        bits_[r * words_ + v.index() / 64] |= std::uint64_t(1) << (v.index() % 64);
        view_rows_[v.index()].push_back(r);
      }
      free_.push_back(static_cast<Count>(inst.views_of(f).size()));
      u_.push_back(u.empty() ? 0.0 : u[i] / unit);
      for (ViewId v : inst.views_of(f)) score_[v.index()] += u_.back();
    }
    by_ratio_.resize(weight_.size());
    sort_by_ratio();
    sel_.assign(weight_.size(), 0);
    order_.resize(weight_.size());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
      return free_[a] != free_[b] ? free_[a] < free_[b] : weight_[a] > weight_[b];
    });
  }

  // The open rows by u / weight, the order of the knapsack in lagrangian().
  void sort_by_ratio() {
    std::iota(by_ratio_.begin(), by_ratio_.end(), 0);
    std::stable_sort(by_ratio_.begin(), by_ratio_.end(),
                     [&](int a, int b) { return u_[a] / weight_[a] < u_[b] / weight_[b]; });
  }

  // After u_ changed: the views' scores summed afresh over the open rows,
  // and (`sort`) the knapsack's order.
  void rescore(bool sort = true) {
    std::fill(score_.begin(), score_.end(), 0.0);
    for (int r = 0; r < static_cast<int>(weight_.size()); ++r)
      if (open(r) && u_[r] != 0) {
        const std::uint64_t* b = bits_.data() + static_cast<std::size_t>(r) * words_;
        for (int w = 0; w < words_; ++w)
          for (std::uint64_t x = b[w]; x; x &= x - 1) score_[w * 64 + std::countr_zero(x)] += u_[r];
      }
    if (sort) sort_by_ratio();
  }

  // Dead weight above this leaves less than R covered (with a relative
  // margin against rounding in the running sums: never a false refutation).
  double slack_budget() const { return budget_ + 1e-9 * p_.inst.coverable_weight(); }

  // Row r leaves (sign -1) or rejoins (+1) the open rows: the views' scores
  // sum u over open rows only.
  void reopen(int r, double sign) {
    if (u_[r] == 0) return;
    const std::uint64_t* b = bits_.data() + static_cast<std::size_t>(r) * words_;
    for (int w = 0; w < words_; ++w)
      for (std::uint64_t x = b[w]; x; x &= x - 1) score_[w * 64 + std::countr_zero(x)] += sign * u_[r];
  }
  void select(int j) {
    chosen_.push_back(j);
    selected_bit(j, true);
    for (int r : view_rows_[j]) {
      if (sel_[r]++ == 0) {
        covered_ += weight_[r];
        reopen(r, -1);
      }
      --free_[r];
    }
  }
  void unselect(int j) {
    chosen_.pop_back();
    selected_bit(j, false);
    for (int r : view_rows_[j]) {
      if (--sel_[r] == 0) {
        covered_ -= weight_[r];
        reopen(r, +1);
      }
      ++free_[r];
    }
  }
  void exclude(int j) {
    excluded_[j / 64] |= std::uint64_t(1) << (j % 64);
    for (int r : view_rows_[j])
      if (--free_[r] == 0 && sel_[r] == 0) {
        dead_ += weight_[r];
        reopen(r, -1);
      }
  }
  void unexclude(int j) {
    excluded_[j / 64] &= ~(std::uint64_t(1) << (j % 64));
    for (int r : view_rows_[j])
      if (free_[r]++ == 0 && sel_[r] == 0) {
        dead_ -= weight_[r];
        reopen(r, +1);
      }
  }
  void selected_bit(int j, bool on) {
    if (on)
      selected_[j / 64] |= std::uint64_t(1) << (j % 64);
    else
      selected_[j / 64] &= ~(std::uint64_t(1) << (j % 64));
  }
  bool is_free(int j) const { return !((excluded_[j / 64] | selected_[j / 64]) >> (j % 64) & 1); }

  // The Lagrangian bound of the node's question for the root LP's duals u
  // restricted to open rows (any multipliers >= 0 are valid; rows covered or
  // dead leave their linking rows). For a cover X of at most k views below
  // this node and y its covered open rows, sum_{i open} u_i y_i <=
  // sum_{j in X} score_j, so
  //   |X| >= |chosen| + sum_{j in X free} (1 - score_j) + u^T y,
  // the second term at least the sum of the k - |chosen| most negative
  // reduced costs (the cardinality of the question), the third at least the
  // fractional knapsack over open rows for the weight still missing
  // (verify.cpp, lagrangian_bound).
  double lagrangian() {
    double bound = static_cast<double>(chosen_.size());
    negative_.clear();
    for (int j = 0; j < n_; ++j)
      if (is_free(j) && score_[j] > 1.0) negative_.push_back(1.0 - score_[j]);
    const std::size_t room = static_cast<std::size_t>(k_) - chosen_.size();
    if (negative_.size() > room) std::nth_element(negative_.begin(), negative_.begin() + room, negative_.end());
    for (std::size_t q = 0; q < std::min(room, negative_.size()); ++q) bound += negative_[q];
    double need = p_.required - covered_;
    for (int r : by_ratio_) {
      if (need <= 0) break;
      if (!open(r)) continue;
      const double y = weight_[r] <= need ? 1.0 : need / weight_[r];
      need -= weight_[r] * y;
      bound += u_[r] * y;
    }
    return need > 1e-12 * p_.inst.coverable_weight() ? std::numeric_limits<double>::infinity() : bound;
  }

  // lagrangian() with its subgradient on the open rows into g (zero
  // elsewhere): g_r = y_r - |X and V(r)| for the views X (the most negative
  // reduced costs) and the knapsack's y that attain the bound.
  double lagrangian_subgradient(std::vector<double>& g) {
    std::fill(g.begin(), g.end(), 0.0);
    double bound = static_cast<double>(chosen_.size());
    reduced_.clear();
    for (int j = 0; j < n_; ++j)
      if (is_free(j) && score_[j] > 1.0) reduced_.push_back({1.0 - score_[j], j});
    const std::size_t room = static_cast<std::size_t>(k_) - chosen_.size();
    if (reduced_.size() > room) std::nth_element(reduced_.begin(), reduced_.begin() + room, reduced_.end());
    for (std::size_t q = 0; q < std::min(room, reduced_.size()); ++q) {
      bound += reduced_[q].first;
      for (int r : view_rows_[reduced_[q].second])
        if (open(r)) g[r] -= 1.0;
    }
    const double need = p_.required - covered_;
    const double missing = need - knapsack_by_selection(need, bound, g);
    return missing > 1e-12 * p_.inst.coverable_weight() ? std::numeric_limits<double>::infinity() : bound;
  }

  // The fractional knapsack of lagrangian() without by_ratio_ (stale while
  // the multipliers move): the open rows of lowest u / weight that weigh
  // `need`, found by weighted quickselect; their u y added to `bound`,
  // their y to g. Returns the weight taken.
  double knapsack_by_selection(double need, double& bound, std::vector<double>& g) {
    ratio_.clear();
    for (int r = 0; r < static_cast<int>(weight_.size()); ++r)
      if (open(r)) ratio_.push_back({u_[r] / weight_[r], r});
    const auto take = [&](std::size_t from, std::size_t to) {
      double w = 0;
      for (std::size_t q = from; q < to; ++q) {
        const int r = ratio_[q].second;
        w += weight_[r];
        bound += u_[r];
        g[r] += 1.0;
      }
      return w;
    };
    std::size_t lo = 0, hi = ratio_.size();
    double taken = 0;
    while (hi > lo && need - taken > 0) {
      if (hi - lo == 1) {
        const int r = ratio_[lo].second;
        const double y = std::min(1.0, (need - taken) / weight_[r]);
        bound += u_[r] * y;
        g[r] += y;
        return taken + weight_[r] * y;
      }
      const std::size_t mid = lo + (hi - lo) / 2;
      std::nth_element(ratio_.begin() + lo, ratio_.begin() + mid, ratio_.begin() + hi);
      double left = 0;
      for (std::size_t q = lo; q < mid; ++q) left += weight_[ratio_[q].second];
      if (left >= need - taken) {
        hi = mid;
      } else {
        taken += take(lo, mid);
        lo = mid;
      }
    }
    return taken;
  }

  // Subgradient steps on the node's multipliers, from the parent's, towards
  // the bound k + 1 (Polyak's step, halved after two steps without a better
  // bound); u_ is left holding the best multipliers seen. Any u >= 0 gives a
  // valid bound, so this changes only how much the node prunes.
  void improve_multipliers() {
    std::vector<double> g(weight_.size());
    std::vector<double> best_u = u_;
    double best = -std::numeric_limits<double>::infinity(), lambda = 1.0;
    for (int step = 0, failures = 0;; ++step) {
      const double bound = lagrangian_subgradient(g);
      if (bound > best + 1e-9) {
        best = bound;
        best_u = u_;
        failures = 0;
      } else if (++failures == 2) {
        lambda *= 0.5;
        failures = 0;
      }
      if (!std::isfinite(bound) || best > k_ + 1e-6 || step == sh_.options.subgradient_steps) break;
      double norm = 0;
      for (double x : g) norm += x * x;
      if (norm == 0) break;
      const double t = lambda * (k_ + 1.0 - bound) / norm;
      for (std::size_t r = 0; r < u_.size(); ++r)
        if (g[r] != 0) u_[r] = std::max(0.0, u_[r] + t * g[r]);
      rescore(false);
    }
    u_ = std::move(best_u);
    rescore();
  }

  void beat() {
    const std::int64_t total = sh_.nodes.fetch_add(64, std::memory_order_relaxed) + 64;
    if (std::unique_lock lock(sh_.beat, std::try_to_lock); lock)
      sh_.progress.heartbeat(fmt::format("branch and bound: at most {} views? {} nodes", k_, total));
  }

  bool open(int r) const { return sel_[r] == 0 && free_[r] > 0; }
  // The free views of row r into `out` (words_ long).
  void free_views(int r, std::uint64_t* out) const {
    for (int w = 0; w < words_; ++w) out[w] = bits_[r * words_ + w] & ~excluded_[w];
  }

  // The open row with the fewest free views (the heaviest among those), or
  // -1 when no row is open.
  int branch_row() const {
    int best = -1;
    for (int r : order_)
      if (open(r) && (best < 0 || free_[r] < free_[best] || (free_[r] == free_[best] && weight_[r] > weight_[best])))
        best = r;
    return best;
  }

  // The node's bounds, with reduced-cost fixing in between: a free view j
  // whose selection would raise the Lagrangian bound by 1 - score_j beyond
  // k is in no cover below this node and is excluded (into `fixed`, for the
  // caller to undo). False when a bound exceeds k; else `branch` is the row
  // to branch on.
  bool bounds_hold(std::vector<int>& fixed, int& branch) {
    const double limit = k_ + 1e-6;
    const double bound = lagrangian();
    if (bound > limit) return false;
    for (int j = 0; j < n_; ++j)
      if (is_free(j) && bound + 1.0 - score_[j] > limit) {
        exclude(j);
        fixed.push_back(j);
      }
    if (dead_ > slack_budget()) return false;
    if (!fixed.empty() && lagrangian() > limit) return false;
    branch = branch_row();
    return branch >= 0;
  }

  // 1 a cover (in chosen_), 0 none below this node, -1 stopped.
  int node() {
    // A node of a large instance reads thousands of rows: the clock is
    // checked at every one, so that a run ends at its limit.
    if (frontier_out_ && (static_cast<int>(chosen_.size()) == frontier_ || covered_ >= p_.required)) {
      frontier_out_->push_back({chosen_, excluded_, depth_, reoptimise_ ? u_ : std::vector<double>{}});
      return 0;
    }
    if (term_.stop() || sh_.first_cover.load(std::memory_order_relaxed) < index_) return -1;
    if (++nodes_ % 64 == 0) beat();
    if (covered_ >= p_.required) return 1;
    if (static_cast<int>(chosen_.size()) >= k_) return 0;
    std::vector<int> excluded;
    std::vector<double> parent_u, parent_score;
    std::vector<int> parent_order;
    if (reoptimise_ && depth_ <= sh_.options.subgradient_depth) {
      parent_u = u_;
      parent_score = score_;
      parent_order = by_ratio_;
      improve_multipliers();
    }
    int branch = -1;
    int res = bounds_hold(excluded, branch) ? 0 : 2;
    if (res == 0) {
      std::vector<std::uint64_t> f(words_);
      free_views(branch, f.data());
      for (int w = 0; w < words_ && res == 0; ++w)
        for (std::uint64_t b = f[w]; b && res == 0; b &= b - 1) {
          const int j = w * 64 + std::countr_zero(b);
          select(j);
          res = child();
          if (res == 1) return 1;
          unselect(j);
          exclude(j);
          excluded.push_back(j);
          if (dead_ > slack_budget()) res = 2;
        }
      // Every view of the branching row excluded: it stays uncovered.
      if (res == 0) res = child();
      if (res == 1) return 1;
    }
    for (auto it = excluded.rbegin(); it != excluded.rend(); ++it) unexclude(*it);
    if (!parent_u.empty()) {
      u_.swap(parent_u);
      score_.swap(parent_score);
      by_ratio_.swap(parent_order);
    }
    return res == 2 ? 0 : res;
  }

  int child() {
    ++depth_;
    const int res = node();
    --depth_;
    return res;
  }

  Shared& sh_;
  const Problem& p_;
  const int k_;
  const Termination& term_;
  const int n_, words_;
  int frontier_ = -1;  // collect(): the number of views selected in the subtrees
  int depth_ = 0;      // the current node's depth
  bool reoptimise_ = false;
  std::vector<Subtree>* frontier_out_ = nullptr;
  std::size_t index_ = 0;  // search(): the subtree's number
  std::vector<double> weight_, u_, root_u_, score_, negative_;
  std::vector<std::pair<double, int>> reduced_, ratio_;
  std::vector<int> by_ratio_;
  std::vector<std::uint64_t> bits_;  // row r's views: words_ words from r * words_
  std::vector<std::vector<int>> view_rows_;
  std::vector<Count> free_, sel_;
  std::vector<int> order_, chosen_;
  std::vector<std::uint64_t> excluded_, selected_;
  double budget_ = 0, covered_ = 0, dead_ = 0;
  std::int64_t nodes_ = 0;
};

// The subtrees for `workers` threads: the shallowest depth that gives at
// least 16 a worker (enough to balance subtrees of unequal sizes), at most
// k - 1. -1 when the clock stopped the collection.
template <class Search>
int split(Search& lead, int k, int workers, const std::vector<ViewId>& excluded, std::vector<Subtree>& subtrees) {
  for (int depth = 1;; ++depth) {
    subtrees.clear();
    const int res = lead.collect(excluded, depth, subtrees);
    if (res < 0 || subtrees.empty() || subtrees.size() >= 16u * workers || depth >= k - 1) return res;
  }
}

// The subtrees searched by `workers` threads. The answer is the one of a
// depth-first search: the cover of the first subtree that holds one (later
// subtrees give up once it is known), else none; stopped when the clock
// stopped any subtree before it. Nodes are counted up to that subtree, so
// that the count does not depend on the threads' timing.
template <class Search>
BnbAnswer parallel(Shared& sh, const std::vector<double>& u, const std::vector<Subtree>& subtrees, int workers,
                   std::int64_t nodes) {
  std::vector<SubtreeAnswer> answers(subtrees.size());
  tbb::enumerable_thread_specific<std::unique_ptr<Search>> searches;
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, subtrees.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          std::unique_ptr<Search>& s = searches.local();
          if (!s) s = std::make_unique<Search>(sh, u);
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (sh.first_cover.load() < i) continue;
            answers[i] = s->search(subtrees[i], i);
            if (answers[i].res != 1) continue;
            s.reset();
            std::size_t first = sh.first_cover.load();
            while (i < first && !sh.first_cover.compare_exchange_weak(first, i)) {
            }
          }
        },
        tbb::simple_partitioner());
  });
  BnbAnswer a;
  a.kind = BnbAnswer::Kind::None;
  for (std::size_t i = 0; i < subtrees.size() && i <= sh.first_cover.load(); ++i) {
    nodes += answers[i].nodes;
    if (answers[i].res == -1) a.kind = BnbAnswer::Kind::Stopped;
    if (answers[i].res != 1 || a.kind == BnbAnswer::Kind::Stopped) continue;
    a.kind = BnbAnswer::Kind::Cover;
    for (int j : answers[i].cover) a.cover.push_back(ViewId(j));
  }
  a.nodes = nodes;
  return a;
}

template <class Count>
BnbAnswer answer(Shared& sh, const std::vector<ViewId>& excluded, const std::vector<double>& u) {
  const int workers = sh.options.workers;
  Search<Count> lead(sh, u);
  if (workers <= 1 || sh.k < 2) return lead.run(excluded);
  std::vector<Subtree> subtrees;
  if (split(lead, sh.k, workers, excluded, subtrees) < 0)
    return {.kind = BnbAnswer::Kind::Stopped, .nodes = lead.nodes()};
  return parallel<Search<Count>>(sh, u, subtrees, workers, lead.nodes());
}

}  // namespace

BnbAnswer partial_cover_bnb(const Problem& p, int k, const std::vector<ViewId>& excluded, const std::vector<double>& u,
                            const Termination& term, Progress& progress, const BnbOptions& options) {
  Shared sh{p, k, term, progress, options};
  if (p.inst.num_views() <= static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max()))
    return answer<std::int16_t>(sh, excluded, u);
  return answer<std::int32_t>(sh, excluded, u);
}

}  // namespace vp
