#include "solvers/boundary.hpp"

#include <cmath>

namespace vp {

BoundaryCover::BoundaryCover(const Instance& inst)
    : inst_(inst),
      q_(inst),
      selected_(inst.num_views(), 0),
      covered_(inst.num_faces(), 0),
      edge_count_(inst.num_edges(), 0),
      degree_(inst.num_edges(), 0),
      overlap_(inst.num_views(), 0),
      gain_(inst.num_views(), 0),
      d_bnd_(inst.num_views(), 0),
      uncovered_(inst.num_views(), 0),
      scratch_(inst.num_edges(), 0),
      edge_mark_(inst.num_edges(), 0),
      inc_old_(inst.num_views(), 0),
      inc_new_(inst.num_views(), 0) {
  for (std::size_t e = 0; e < inst.num_edges(); ++e)
    degree_[e] = static_cast<std::int32_t>(inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e))).size());
  // The empty state's boundary gains are instance constants: computed once.
  empty_d_bnd_.resize(inst.num_views());
  for (std::size_t j = 0; j < inst.num_views(); ++j) empty_d_bnd_[j] = compute_delta_boundary(j);
  reset();
}

void BoundaryCover::reset() {
  std::fill(selected_.begin(), selected_.end(), 0);
  std::fill(covered_.begin(), covered_.end(), 0);
  std::fill(edge_count_.begin(), edge_count_.end(), 0);
  std::fill(overlap_.begin(), overlap_.end(), 0);
  d_bnd_ = empty_d_bnd_;
  stale_ = false;
  // Area gains in face order, the same arithmetic as greedy_order (so that
  // NBV(0) reproduces Chvatal's greedy bit for bit).
  for (std::size_t j = 0; j < inst_.num_views(); ++j) {
    double g = 0;
    auto fs = inst_.faces_of(ViewId(static_cast<std::int32_t>(j)));
    for (FaceId f : fs) g += q_.weight[f.index()];
    gain_[j] = g;
    uncovered_[j] = static_cast<std::int32_t>(fs.size());
  }
  order_.clear();
  area_ = boundary_ = 0;
}

double BoundaryCover::compute_delta_boundary(std::size_t j) {
  double dl = 0;
  touched_.clear();
  for (FaceId f : inst_.faces_of(ViewId(static_cast<std::int32_t>(j)))) {
    if (covered_[f.index()]) continue;
    for (EdgeId e : inst_.edges_of(f))
      if (scratch_[e.index()]++ == 0) touched_.push_back(e.value());
  }
  for (auto e : touched_) {
    int c = edge_count_[e];
    dl += q_.length[e] * (static_cast<int>(on_boundary(e, c + scratch_[e])) - static_cast<int>(on_boundary(e, c)));
    scratch_[e] = 0;
  }
  return dl;
}

double BoundaryCover::delta_boundary_from_scratch(ViewId v) {
  return compute_delta_boundary(v.index()) * q_.length_quantum;
}

double BoundaryCover::gain_q(ViewId v) const { return uncovered_[v.index()] > 0 ? gain_[v.index()] : 0.0; }

double BoundaryCover::delta_area(ViewId v) { return gain_q(v) * q_.area_quantum; }

bool BoundaryCover::meets(double required) const {
  return area_ >= q_.required(required, inst_.num_faces());
}

double BoundaryCover::delta_boundary(ViewId v) {
  ensure_fresh();
  return d_bnd_[v.index()] * q_.length_quantum;
}

void BoundaryCover::ensure_fresh() {
  if (!stale_) return;
  stale_ = false;
  for (std::size_t j = 0; j < inst_.num_views(); ++j)
    if (!selected_[j]) d_bnd_[j] = compute_delta_boundary(j);
}

void BoundaryCover::select_lazy(ViewId v) {
  if (selected_[v.index()]) return;
  if (!stale_) boundary_ += d_bnd_[v.index()];
  else boundary_ += compute_delta_boundary(v.index());
  area_ += gain_q(v);
  selected_[v.index()] = 1;
  order_.push_back(v);
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()]) continue;
    covered_[f.index()] = 1;
    for (EdgeId e : inst_.edges_of(f)) ++edge_count_[e.index()];
    for (ViewId w : inst_.views_of(f)) {
      ++overlap_[w.index()];
      gain_[w.index()] -= q_.weight[f.index()];
      --uncovered_[w.index()];
    }
  }
  stale_ = true;
}

void BoundaryCover::select(ViewId v) {
  if (selected_[v.index()]) return;
  ensure_fresh();
  area_ += gain_q(v);
  boundary_ += d_bnd_[v.index()];
  selected_[v.index()] = 1;
  order_.push_back(v);
  const std::int32_t stamp = ++stamp_;
  // 1. Edges of the newly covered faces: for each, the views that see one of
  //    its still-uncovered faces lose their old contribution of that edge.
  //    Faces are marked covered afterwards, so "uncovered before" is the
  //    current flag and "uncovered after" excludes v's faces.
  touched_.clear();
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()]) continue;
    for (EdgeId e : inst_.edges_of(f))
      if (edge_mark_[e.index()] != stamp) {
        edge_mark_[e.index()] = stamp;
        touched_.push_back(e.value());
      }
  }
  // Mark v's faces with a temporary covered flag 2 ("covered by this step").
  for (FaceId f : inst_.faces_of(v))
    if (!covered_[f.index()]) covered_[f.index()] = 2;
  for (auto e : touched_) {
    const int c_old = edge_count_[e];
    const auto faces = inst_.faces_of_edge(EdgeId(e));
    int newly = 0;
    for (FaceId g : faces) newly += covered_[g.index()] == 2;
    const int c_new = c_old + newly;
    const double len = q_.length[e];
    // Contribution of edge e to a view's boundary gain, given how many of the
    // edge's faces the view would newly cover before (io) and after (in).
    auto contrib = [&](int io, int in) {
      double before = static_cast<int>(on_boundary(e, c_old + io)) - static_cast<int>(on_boundary(e, c_old));
      double after = static_cast<int>(on_boundary(e, c_new + in)) - static_cast<int>(on_boundary(e, c_new));
      return len * (after - before);
    };
    if (faces.size() <= 2) {
      // The common case: one or two faces. Views of each face fall in three
      // classes (this face only, the other only, both) with one change each;
      // a merge of the two sorted view lists applies them.
      const char c1 = covered_[faces[0].index()];
      const char c2 = faces.size() == 2 ? covered_[faces[1].index()] : 1;
      const int o1 = c1 != 1, n1 = c1 == 0, o2 = c2 != 1, n2 = c2 == 0;
      const double d1 = o1 ? contrib(o1, n1) : 0, d2 = o2 ? contrib(o2, n2) : 0;
      const double d12 = (o1 || o2) ? contrib(o1 + o2, n1 + n2) : 0;
      auto v1 = o1 ? inst_.views_of(faces[0]) : std::span<const ViewId>{};
      auto v2 = o2 ? inst_.views_of(faces[1]) : std::span<const ViewId>{};
      std::size_t a = 0, b = 0;
      while (a < v1.size() && b < v2.size()) {
        if (v1[a] < v2[b]) d_bnd_[v1[a++].index()] += d1;
        else if (v2[b] < v1[a]) d_bnd_[v2[b++].index()] += d2;
        else {
          d_bnd_[v1[a].index()] += d12;
          ++a, ++b;
        }
      }
      for (; a < v1.size(); ++a) d_bnd_[v1[a].index()] += d1;
      for (; b < v2.size(); ++b) d_bnd_[v2[b].index()] += d2;
    } else {  // non-manifold edge: count per view
      touched_views_.clear();
      for (FaceId g : faces) {
        char cg = covered_[g.index()];
        if (cg == 1) continue;  // covered before: contributes to no view's increment
        for (ViewId w : inst_.views_of(g)) {
          if (inc_old_[w.index()] == 0 && inc_new_[w.index()] == 0) touched_views_.push_back(w.value());
          ++inc_old_[w.index()];
          if (cg == 0) ++inc_new_[w.index()];
        }
      }
      for (auto w : touched_views_) {
        d_bnd_[w] += contrib(inc_old_[w], inc_new_[w]);
        inc_old_[w] = inc_new_[w] = 0;
      }
    }
    edge_count_[e] = c_new;
  }
  // 2. Cover the faces; area gains and overlap counts by decrement.
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()] != 2) continue;
    covered_[f.index()] = 1;
    for (ViewId w : inst_.views_of(f)) {
      ++overlap_[w.index()];
      gain_[w.index()] -= q_.weight[f.index()];
      --uncovered_[w.index()];
    }
  }
}

double BoundaryCover::score(ViewId v, double lambda) {
  ensure_fresh();
  double a = area_ + gain_q(v);  // quanta: the constant scale does not change the argmax
  double l = boundary_ + d_bnd_[v.index()];
  double s = (lambda == 0 || l <= 0) ? a : a / std::pow(l, lambda);
  return s / inst_.view_cost[v.index()];
}

ViewId BoundaryCover::nbv(double lambda) {
  const std::size_t n = inst_.num_views();
  const bool restrict = lambda != 0 && !order_.empty();
  for (int pass = restrict ? 0 : 1; pass < 2; ++pass) {
    ViewId best(-1);
    double best_s = -1;
    for (std::size_t j = 0; j < n; ++j) {
      if (selected_[j] || (pass == 0 && overlap_[j] == 0)) continue;
      ViewId v(static_cast<std::int32_t>(j));
      double da = gain_q(v);
      if (!(da > 0)) continue;
      // lambda = 0: the greedy score (gain per cost), compared without the
      // constant A so that ties and rounding match Chvatal's greedy exactly.
      double s = lambda == 0 ? da / inst_.view_cost[j] : score(v, lambda);
      if (s > best_s) {
        best_s = s;
        best = v;
      }
    }
    if (best.value() >= 0) return best;
  }
  return ViewId(-1);
}

double BoundaryCover::boundary_from_scratch() const {
  double l = 0;
  for (std::size_t e = 0; e < inst_.num_edges(); ++e) {
    int c = 0;
    for (FaceId f : inst_.faces_of_edge(EdgeId(static_cast<std::int32_t>(e)))) c += covered_[f.index()];
    if (on_boundary(e, c)) l += q_.length[e];
  }
  return l * q_.length_quantum;
}

}  // namespace vp
