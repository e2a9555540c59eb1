// The state of one solution, updated incrementally (the OR-tools
// SetCoverInvariant idea): selected flags, per-face cover counts, covered weight
// and cost. Heuristics share it; verification does not (solution/verify.cpp).
// Unlike BoundaryCover (solvers/boundary.hpp) it has a single consistency
// level: every operation leaves all of it current (the weight and cost as
// running sums, equal to their definition up to rounding); check() says so
// from the selection alone.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "instance/instance.hpp"

namespace vp {

class CoverState {
 public:
  explicit CoverState(const Instance& inst);
  const Instance& instance() const { return inst_; }

  void select(ViewId v);
  void deselect(ViewId v);
  // Selects `views` (none of them selected yet) given the cover counts the
  // caller computed: by face, count(f) plus the number of `views` that see
  // f. The covered weight is summed afresh over the faces. Greedy counts the
  // faces of its picks while it covers them, so it need not read the chosen
  // views again.
  void adopt(std::span<const ViewId> views, std::vector<int> counts);
  void clear();
  bool selected(ViewId v) const { return selected_[v.index()]; }
  int count(FaceId f) const { return count_[f.index()]; }
  const std::vector<int>& counts() const { return count_; }
  double covered() const { return covered_; }
  double cost() const { return cost_; }
  const std::vector<ViewId>& order() const { return order_; }

  double gain(ViewId v) const;  // weight v would newly cover
  double loss(ViewId v) const;  // weight only v covers (lost if removed)
  // Whether removing v keeps covered() - loss(v) >= required: the same
  // answer, but stops reading v's faces once a part of its loss is too much.
  bool removable(ViewId v, double required) const;

  // Where the state differs from its definition recomputed from the selected
  // views (empty: consistent; the sums within a relative 1e-9).
  std::vector<std::string> check() const;

 private:
  double weight_with_count(ViewId v, int count) const;

  const Instance& inst_;
  std::vector<char> selected_;
  std::vector<int> count_;
  std::vector<ViewId> order_;
  double covered_ = 0, cost_ = 0;
};

// Removes views whose loss keeps the target, most expensive first (ties: the
// latest selected first). The shared local-improvement pass of every heuristic.
void remove_redundant(CoverState& s, double required);

// 2-for-1 swaps: replace two selected views by one unselected view when the
// target still holds and cost drops; then redundancy removal. Bounded by the
// termination check passed in.
void improve_swaps(CoverState& s, double required, const std::function<bool()>& stop);

}  // namespace vp
