// Row-weighting local search (Gao, Weise & Li, "An efficient local search
// heuristic with row weighting for the unicost set covering problem", EJOR 246,
// 2015: RWLS). Rows (faces) carry weights w_i that grow while they stay
// uncovered; a view's score is the weighted area it would newly cover
// (unselected) or minus the weighted area only it covers (selected). Each step:
// while the target holds, record the solution and drop the view of best score;
// then drop one more view (not the one just added), and add the best-scoring
// view (not the one just dropped) of a random uncovered face; raise the weights
// of uncovered faces. Ties go to the view changed longest ago (RWLS's time
// stamps). For partial cover the target is covered weight >= R, and scores are
// divided by view cost (the weighted variant). Anytime; seeded.
#include <fmt/format.h>

#include <random>

#include "solvers/coverage.hpp"
#include "solvers/solvers.hpp"

namespace vp {

namespace {

class Rwls {
 public:
  Rwls(const Instance& inst, std::uint64_t seed)
      : inst_(inst),
        count_(inst.num_faces(), 0),
        weight_(inst.num_faces(), 1.0),
        score_(inst.num_views(), 0.0),
        selected_(inst.num_views(), 0),
        stamp_(inst.num_views(), 0),
        pos_in_uncovered_(inst.num_faces(), -1),
        rng_(seed) {
    for (std::size_t i = 0; i < inst.num_faces(); ++i)
      if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) add_uncovered(static_cast<std::int32_t>(i));
    for (std::size_t j = 0; j < inst.num_views(); ++j)
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) score_[j] += inst.face_weight[f.index()];
  }

  void add(std::int32_t j, std::int64_t now) {
    selected_[j] = 1;
    stamp_[j] = now;
    cost_ += inst_.view_cost[j];
    for (FaceId f : inst_.faces_of(ViewId(j))) {
      auto i = f.index();
      double wa = weight_[i] * inst_.face_weight[i];
      if (count_[i] == 0) {
        covered_ += inst_.face_weight[i];
        remove_uncovered(static_cast<std::int32_t>(i));
        for (ViewId k : inst_.views_of(f)) score_[k.index()] -= wa;  // no longer a gain for anyone
        score_[j] -= wa;                                             // now j's sole-cover loss
      } else if (count_[i] == 1) {
        for (ViewId k : inst_.views_of(f))
          if (selected_[k.index()] && k.value() != j) score_[k.index()] += wa;  // no longer sole cover
      }
      ++count_[i];
    }
  }

  void remove(std::int32_t j, std::int64_t now) {
    selected_[j] = 0;
    stamp_[j] = now;
    cost_ -= inst_.view_cost[j];
    for (FaceId f : inst_.faces_of(ViewId(j))) {
      auto i = f.index();
      double wa = weight_[i] * inst_.face_weight[i];
      --count_[i];
      if (count_[i] == 0) {
        covered_ -= inst_.face_weight[i];
        add_uncovered(static_cast<std::int32_t>(i));
        score_[j] += wa;
        for (ViewId k : inst_.views_of(f)) score_[k.index()] += wa;
      } else if (count_[i] == 1) {
        for (ViewId k : inst_.views_of(f))
          if (selected_[k.index()]) score_[k.index()] -= wa;  // k became the sole cover
      }
    }
  }

  void raise_weights() {
    for (auto i : uncovered_) {
      weight_[i] += 1.0;
      for (ViewId k : inst_.views_of(FaceId(i))) score_[k.index()] += inst_.face_weight[i];
    }
  }

  // Best selected view to drop (highest score per cost), skipping `tabu`.
  std::int32_t best_selected(std::int32_t tabu) const {
    std::int32_t best = -1;
    for (std::size_t j = 0; j < selected_.size(); ++j)
      if (selected_[j] && static_cast<std::int32_t>(j) != tabu && better(static_cast<std::int32_t>(j), best))
        best = static_cast<std::int32_t>(j);
    return best;
  }
  std::int32_t best_adder(std::int32_t face, std::int32_t tabu) const {
    std::int32_t best = -1;
    for (ViewId k : inst_.views_of(FaceId(face)))
      if (k.value() != tabu && better(k.value(), best)) best = k.value();
    return best;
  }
  std::int32_t random_uncovered() { return uncovered_[rng_() % uncovered_.size()]; }
  bool has_uncovered() const { return !uncovered_.empty(); }
  double covered() const { return covered_; }
  double cost() const { return cost_; }
  std::vector<ViewId> selection() const {
    std::vector<ViewId> out;
    for (std::size_t j = 0; j < selected_.size(); ++j)
      if (selected_[j]) out.push_back(ViewId(static_cast<std::int32_t>(j)));
    return out;
  }
  bool is_selected(std::int32_t j) const { return selected_[j]; }

 private:
  bool better(std::int32_t a, std::int32_t b) const {
    if (b < 0) return true;
    double sa = score_[a] / inst_.view_cost[a], sb = score_[b] / inst_.view_cost[b];
    if (sa != sb) return sa > sb;
    return stamp_[a] < stamp_[b];
  }
  void add_uncovered(std::int32_t i) {
    pos_in_uncovered_[i] = static_cast<std::int32_t>(uncovered_.size());
    uncovered_.push_back(i);
  }
  void remove_uncovered(std::int32_t i) {
    auto p = pos_in_uncovered_[i];
    auto last = uncovered_.back();
    uncovered_[p] = last;
    pos_in_uncovered_[last] = p;
    uncovered_.pop_back();
    pos_in_uncovered_[i] = -1;
  }

  const Instance& inst_;
  std::vector<int> count_;
  std::vector<double> weight_, score_;
  std::vector<char> selected_;
  std::vector<std::int64_t> stamp_;
  std::vector<std::int32_t> uncovered_, pos_in_uncovered_;
  std::mt19937_64 rng_;
  double covered_ = 0, cost_ = 0;
};

class LocalSearch final : public Solver {
 public:
  SolverResult solve(const Problem& p, const ParamSet&, const Termination& term, Progress& progress) override {
    const Instance& inst = p.inst;
    SolverResult r;
    CoverState init(inst);
    if (!pruned_greedy(p, init, progress)) return infeasible(std::move(r));
    std::vector<ViewId> best = init.order();
    double best_cost = init.cost();
    Rwls ls(inst, p.seed);
    std::int64_t now = 0;
    for (ViewId v : best) ls.add(v.value(), ++now);
    std::int32_t last_added = -1, last_removed = -1;
    std::int64_t it = 0;
    while (!term.done(it, best_cost)) {
      progress.heartbeat(fmt::format("rwls step {}", it));
      while (ls.covered() >= p.required) {
        if (ls.cost() < best_cost - 1e-9) {
          best_cost = ls.cost();
          best = ls.selection();
          progress.improved(best_cost, fmt::format("rwls step {}", it));
        }
        std::int32_t j = ls.best_selected(-1);
        if (j < 0) break;
        ls.remove(j, ++now);
      }
      std::int32_t drop = ls.best_selected(last_added);
      if (drop >= 0) {
        ls.remove(drop, ++now);
        last_removed = drop;
      }
      if (!ls.has_uncovered()) continue;
      std::int32_t face = ls.random_uncovered();
      std::int32_t add = ls.best_adder(face, last_removed);
      if (add < 0) add = ls.best_adder(face, -1);
      if (add >= 0 && !ls.is_selected(add)) {
        ls.add(add, ++now);
        last_added = add;
      }
      ls.raise_weights();
      ++it;
    }
    CoverState s(inst);
    for (ViewId v : greedy_ordering(inst, best)) s.select(v);
    remove_redundant(s, p.required);
    r.selected = s.order();
    r.status = term.timed_out() ? SolveStatus::TimeLimit : SolveStatus::Feasible;
    r.extra["iterations"] = it;
    return r;
  }
};
}  // namespace

SolverEntry local_search_entry() {
  SolverInfo info{
      "local-search",
      "row-weighting local search (RWLS) from greedy: weighted scores, time-stamp ties, tabu on the last "
      "move; cost-weighted scores for weighted and partial cover; anytime until the time or iteration limit",
      "Gao, Weise & Li 2015 (RWLS)",
      {},
      {.anytime = true, .stochastic = true, .reduces = true}};
  return {info, [] { return std::make_unique<LocalSearch>(); }};
}

}  // namespace vp
