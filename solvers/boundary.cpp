#include "solvers/boundary.hpp"

#include <cmath>

namespace vp {

BoundaryCover::BoundaryCover(const Instance& inst)
    : inst_(inst),
      selected_(inst.num_views(), 0),
      covered_(inst.num_faces(), 0),
      edge_count_(inst.num_edges(), 0),
      degree_(inst.num_edges(), 0),
      overlap_(inst.num_views(), 0),
      gain_(inst.num_views(), 0),
      d_bnd_(inst.num_views(), 0),
      fresh_(inst.num_views(), 0),
      scratch_(inst.num_edges(), 0),
      uncovered_(inst.num_views(), 0),
      dirty_mark_(inst.num_views(), -1) {
  reset();
  for (std::size_t e = 0; e < inst.num_edges(); ++e)
    degree_[e] = static_cast<std::int32_t>(inst.faces_of_edge(EdgeId(static_cast<std::int32_t>(e))).size());
}

void BoundaryCover::reset() {
  std::fill(selected_.begin(), selected_.end(), 0);
  std::fill(covered_.begin(), covered_.end(), 0);
  std::fill(edge_count_.begin(), edge_count_.end(), 0);
  std::fill(overlap_.begin(), overlap_.end(), 0);
  std::fill(fresh_.begin(), fresh_.end(), 0);
  // Area gains in face order, the same arithmetic as greedy_order (so that
  // NBV(0) reproduces Chvatal's greedy bit for bit).
  for (std::size_t j = 0; j < inst_.num_views(); ++j) {
    double g = 0;
    auto fs = inst_.faces_of(ViewId(static_cast<std::int32_t>(j)));
    for (FaceId f : fs) g += inst_.face_weight[f.index()];
    gain_[j] = g;
    uncovered_[j] = static_cast<std::int32_t>(fs.size());
  }
  order_.clear();
  area_ = boundary_ = 0;
}

void BoundaryCover::refresh(std::size_t j) {
  double dl = 0;
  touched_.clear();
  for (FaceId f : inst_.faces_of(ViewId(static_cast<std::int32_t>(j)))) {
    if (covered_[f.index()]) continue;
    for (EdgeId e : inst_.edges_of(f)) {
      if (scratch_[e.index()]++ == 0) touched_.push_back(e.value());
    }
  }
  for (auto e : touched_) {
    int c = edge_count_[e];
    dl += inst_.edge_length[e] * (static_cast<int>(on_boundary(e, c + scratch_[e])) - static_cast<int>(on_boundary(e, c)));
    scratch_[e] = 0;
  }
  d_bnd_[j] = dl;
  fresh_[j] = 1;
}

double BoundaryCover::delta_area(ViewId v) { return uncovered_[v.index()] > 0 ? gain_[v.index()] : 0.0; }

double BoundaryCover::delta_boundary(ViewId v) {
  if (!fresh_[v.index()]) refresh(v.index());
  return d_bnd_[v.index()];
}

void BoundaryCover::select(ViewId v) {
  if (selected_[v.index()]) return;
  if (!fresh_[v.index()]) refresh(v.index());
  area_ += delta_area(v);
  boundary_ += d_bnd_[v.index()];
  selected_[v.index()] = 1;
  order_.push_back(v);
  // Newly covered faces change the gains of every view that sees them or a
  // face sharing an edge with them: only those are marked stale.
  const auto stamp = static_cast<std::int32_t>(order_.size());
  auto mark = [&](FaceId f) {
    for (ViewId w : inst_.views_of(f))
      if (dirty_mark_[w.index()] != stamp) {
        dirty_mark_[w.index()] = stamp;
        fresh_[w.index()] = 0;
      }
  };
  for (FaceId f : inst_.faces_of(v)) {
    if (covered_[f.index()]) continue;
    covered_[f.index()] = 1;
    for (ViewId w : inst_.views_of(f)) {
      ++overlap_[w.index()];
      gain_[w.index()] -= inst_.face_weight[f.index()];
      --uncovered_[w.index()];
    }
    mark(f);
    for (EdgeId e : inst_.edges_of(f)) {
      ++edge_count_[e.index()];
      for (FaceId g : inst_.faces_of_edge(e)) mark(g);
    }
  }
}

double BoundaryCover::score(ViewId v, double lambda) {
  double a = area_ + delta_area(v);
  double l = boundary_ + delta_boundary(v);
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
      double da = delta_area(v);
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
    if (on_boundary(e, c)) l += inst_.edge_length[e];
  }
  return l;
}

}  // namespace vp
