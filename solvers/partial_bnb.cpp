#include "solvers/partial_bnb.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <numeric>

namespace vp {

namespace {

class Search {
 public:
  Search(const Problem& p, int k, const std::vector<double>& u, const Termination& term, Progress& progress)
      : p_(p),
        k_(k),
        term_(term),
        progress_(progress),
        n_(static_cast<int>(p.inst.num_views())),
        words_((n_ + 63) / 64) {
    build_rows(u);
    budget_ = p.inst.coverable_weight() - p.required;
    excluded_.assign(words_, 0);
    selected_.assign(words_, 0);
  }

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
      free_.push_back(static_cast<int>(inst.views_of(f).size()));
      u_.push_back(u.empty() ? 0.0 : u[i] / unit);
      for (ViewId v : inst.views_of(f)) score_[v.index()] += u_.back();
    }
    by_ratio_.resize(weight_.size());
    std::iota(by_ratio_.begin(), by_ratio_.end(), 0);
    std::stable_sort(by_ratio_.begin(), by_ratio_.end(),
                     [&](int a, int b) { return u_[a] / weight_[a] < u_[b] / weight_[b]; });
    sel_.assign(weight_.size(), 0);
    order_.resize(weight_.size());
    std::iota(order_.begin(), order_.end(), 0);
    std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
      return free_[a] != free_[b] ? free_[a] < free_[b] : weight_[a] > weight_[b];
    });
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
    if (term_.stop()) return -1;
    if (++nodes_ % 64 == 0)
      progress_.heartbeat(fmt::format("branch and bound: at most {} views? {} nodes", k_, nodes_));
    if (covered_ >= p_.required) return 1;
    if (static_cast<int>(chosen_.size()) >= k_) return 0;
    std::vector<int> excluded;
    int branch = -1;
    int res = bounds_hold(excluded, branch) ? 0 : 2;
    if (res == 0) {
      std::vector<std::uint64_t> f(words_);
      free_views(branch, f.data());
      for (int w = 0; w < words_ && res == 0; ++w)
        for (std::uint64_t b = f[w]; b && res == 0; b &= b - 1) {
          const int j = w * 64 + std::countr_zero(b);
          select(j);
          res = node();
          if (res == 1) return 1;
          unselect(j);
          exclude(j);
          excluded.push_back(j);
          if (dead_ > slack_budget()) res = 2;
        }
      // Every view of the branching row excluded: it stays uncovered.
      if (res == 0) res = node();
      if (res == 1) return 1;
    }
    for (auto it = excluded.rbegin(); it != excluded.rend(); ++it) unexclude(*it);
    return res == 2 ? 0 : res;
  }

  const Problem& p_;
  const int k_;
  const Termination& term_;
  Progress& progress_;
  const int n_, words_;
  std::vector<double> weight_, u_, score_, negative_;
  std::vector<int> by_ratio_;
  std::vector<std::uint64_t> bits_;  // row r's views: words_ words from r * words_
  std::vector<std::vector<int>> view_rows_;
  std::vector<int> free_, sel_, order_, chosen_;
  std::vector<std::uint64_t> excluded_, selected_;
  double budget_ = 0, covered_ = 0, dead_ = 0;
  std::int64_t nodes_ = 0;
};

}  // namespace

BnbAnswer partial_cover_bnb(const Problem& p, int k, const std::vector<ViewId>& excluded, const std::vector<double>& u,
                            const Termination& term, Progress& progress) {
  Search s(p, k, u, term, progress);
  return s.run(excluded);
}

}  // namespace vp
