// Covered area A(X) and boundary length L(X) of the covered submesh, maintained
// incrementally (Kaba et al. 2017, eq. 3-4), and the lambda-greedy next-best-view
// step NBV(lambda) of Kaba Alg. 1. Shared by lambda-greedy, alternating-lambda
// and the RL agents.
//
// Boundary rule for an edge with d adjacent faces of which c are covered: it is
// on bd(X) when c >= 1 and (c < d or d == 1). For manifold meshes this is eq. 4
// exactly (an interior edge is on the boundary when exactly one side is covered;
// a mesh-boundary edge when its face is covered). A non-manifold edge (d > 2)
// counts as boundary while it is partially covered: the covered sheet has a
// rim there. Without adjacency (OR-Library) L = 0 and L^lambda is taken as 1.
#pragma once
#include <vector>

#include "instance/instance.hpp"
#include "solvers/quantize.hpp"

namespace vp {

class BoundaryCover {
 public:
  explicit BoundaryCover(const Instance& inst);
  const Instance& instance() const { return inst_; }

  void reset();
  // True when the covered area meets `required` (true weight units), decided
  // exactly on the quantized weights (solvers/quantize.hpp).
  bool meets(double required) const;
  void select(ViewId v);
  // Like select, but leaves the boundary gains stale; they are recomputed for
  // all views on the next use. Cheaper when several views are replayed at once
  // (the RL environment rebuilding a state).
  void select_lazy(ViewId v);
  bool selected(ViewId v) const { return selected_[v.index()]; }
  // A(X) and L(X) in true units (the quantized values times their quantum).
  double area() const { return area_ * q_.area_quantum; }
  double boundary() const { return boundary_ * q_.length_quantum; }
  const std::vector<ViewId>& order() const { return order_; }

  // Area and boundary change if v were added now. Both are kept exact for every
  // view after each selection: the area gain by decrement, the boundary change
  // by re-evaluating only the edges of newly covered faces for the views that
  // see a face on them (about two passes over the face-view pairs per run).
  double delta_area(ViewId v);
  double delta_boundary(ViewId v);

  // Kaba eq. 3 for the union with view v: f = A(F u f_v) / L(F u f_v)^lambda,
  // divided by the view cost (1 in the paper's case).
  double score(ViewId v, double lambda);

  // Kaba Alg. 1: the view maximising the score among those overlapping the
  // covered submesh (all views while nothing is covered). lambda = 0 drops the
  // overlap restriction, so that NBV(0) is exactly Chvatal's greedy step.
  // Fallback when no overlapping view adds area: all views. Ties: lowest id.
  // Returns ViewId(-1) when no view adds area.
  ViewId nbv(double lambda);

  // L(X) and the boundary change of v recomputed from scratch (tests compare
  // them with the incremental values).
  double boundary_from_scratch() const;
  double delta_boundary_from_scratch(ViewId v);

 private:
  double compute_delta_boundary(std::size_t j);
  double gain_q(ViewId v) const;
  bool on_boundary(std::size_t e, int covered) const {
    int d = static_cast<int>(degree_[e]);
    return covered >= 1 && (covered < d || d == 1);
  }
  const Instance& inst_;
  Quantized q_;
  std::vector<char> selected_, covered_;
  std::vector<int> edge_count_;
  std::vector<std::int32_t> degree_;
  std::vector<int> overlap_;          // |S_j intersect F|
  std::vector<double> gain_, d_bnd_;    // gain_: exact area gain, maintained by decrement
  std::vector<std::int32_t> uncovered_;  // uncovered faces per view (exact zero test)
  std::vector<double> empty_d_bnd_;  // L(S_j): the boundary gains of the empty state
  std::vector<int> scratch_;          // per-edge increments while evaluating
  std::vector<std::int32_t> touched_, edge_mark_;
  std::vector<int> inc_old_, inc_new_;  // per-view scratch while updating an edge
  std::vector<std::int32_t> touched_views_;
  std::vector<ViewId> order_;
  void ensure_fresh();
  double area_ = 0, boundary_ = 0;
  std::int32_t stamp_ = 0;
  bool stale_ = false;
};

}  // namespace vp
