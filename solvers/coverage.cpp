#include "solvers/coverage.hpp"

#include "solvers/quantize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

namespace vp {

CoverState::CoverState(const Instance& inst)
    : inst_(inst), selected_(inst.num_views(), 0), count_(inst.num_faces(), 0) {}

void CoverState::select(ViewId v) {
  if (selected_[v.index()]) return;
  selected_[v.index()] = 1;
  cost_ += inst_.view_cost[v.index()];
  // Branch-free, with four sums: whether a face is new is unpredictable where
  // views overlap, and one add chain would bind the loop.
  const auto& w = inst_.face_weight;
  covered_ += inst_.visit_faces_of(
      v, [&](auto faces) { return four_sums(faces, [&](std::size_t i) { return count_[i]++ == 0 ? w[i] : 0.0; }); });
  order_.push_back(v);
}

void CoverState::adopt(std::span<const ViewId> views, std::vector<int> counts) {
  count_ = std::move(counts);
  for (ViewId v : views) {
    selected_[v.index()] = 1;
    cost_ += inst_.view_cost[v.index()];
    order_.push_back(v);
  }
  const auto& w = inst_.face_weight;
  double g[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= count_.size(); i += 4)
    for (std::size_t u = 0; u < 4; ++u) g[u] += count_[i + u] > 0 ? w[i + u] : 0.0;
  for (; i < count_.size(); ++i) g[0] += count_[i] > 0 ? w[i] : 0.0;
  covered_ = (g[0] + g[1]) + (g[2] + g[3]);
}

void CoverState::deselect(ViewId v) {
  if (!selected_[v.index()]) return;
  selected_[v.index()] = 0;
  cost_ -= inst_.view_cost[v.index()];
  inst_.visit_faces_of(v, [&](auto faces) {
    for (auto f : faces)
      if (--count_[index_of(f)] == 0) covered_ -= inst_.face_weight[index_of(f)];
  });
  order_.erase(std::find(order_.begin(), order_.end(), v));
}

std::vector<std::string> CoverState::check() const {
  std::vector<std::string> out;
  std::vector<int> count(inst_.num_faces(), 0);
  double cost = 0;
  std::size_t flagged = 0;
  for (ViewId v : order_) {
    if (!selected_[v.index()]) out.push_back(fmt::format("view {} in the order but not flagged", v.value()));
    cost += inst_.view_cost[v.index()];
    for (FaceId f : inst_.faces_of(v)) ++count[f.index()];
  }
  for (char c : selected_) flagged += c != 0;
  if (flagged != order_.size()) out.push_back("selected flags and the order disagree");
  double covered = 0;
  for (std::size_t i = 0; i < count.size(); ++i) {
    if (count[i] != count_[i]) out.push_back(fmt::format("face {}: count {} against {}", i, count_[i], count[i]));
    if (count[i] > 0) covered += inst_.face_weight[i];
  }
  const auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
  };
  if (!near(covered, covered_)) out.push_back(fmt::format("covered weight {} against {}", covered_, covered));
  if (!near(cost, cost_)) out.push_back(fmt::format("cost {} against {}", cost_, cost));
  return out;
}

void CoverState::clear() {
  std::fill(selected_.begin(), selected_.end(), 0);
  std::fill(count_.begin(), count_.end(), 0);
  order_.clear();
  covered_ = cost_ = 0;
}

// Weight of v's faces whose cover count is `count`, branch-free in four sums.
double CoverState::weight_with_count(ViewId v, int count) const {
  const auto& w = inst_.face_weight;
  return inst_.visit_faces_of(
      v, [&](auto faces) { return four_sums(faces, [&](std::size_t i) { return count_[i] == count ? w[i] : 0.0; }); });
}

double CoverState::gain(ViewId v) const { return weight_with_count(v, 0); }
double CoverState::loss(ViewId v) const { return weight_with_count(v, 1); }

bool CoverState::removable(ViewId v, double required) const {
  // The loss in the same four sums as loss(), tested every 256 faces: the
  // weights are not negative and rounding is monotone, so a part of the sum
  // never exceeds the whole, and covered - part < required implies
  // covered - loss < required. A view that is not redundant (most of a
  // greedy run's) usually fails after its first blocks.
  const auto& w = inst_.face_weight;
  const bool too_much = inst_.visit_faces_of(v, [&](auto faces) {
    double g[4] = {0, 0, 0, 0};
    constexpr std::size_t kBlock = 256;
    for (std::size_t b = 0; b + kBlock <= faces.size(); b += kBlock) {
      for (std::size_t k = b; k < b + kBlock; k += 4)
        for (std::size_t u = 0; u < 4; ++u) {
          const std::size_t i = index_of(faces[k + u]);
          g[u] += count_[i] == 1 ? w[i] : 0.0;
        }
      if (covered_ - ((g[0] + g[1]) + (g[2] + g[3])) < required) return true;
    }
    return false;
  });
  return !too_much && covered_ - loss(v) >= required;
}

void remove_redundant(CoverState& s, double required) {
  std::vector<ViewId> order = s.order();
  std::vector<std::size_t> idx(order.size());
  std::iota(idx.begin(), idx.end(), 0);
  const auto& cost = s.instance().view_cost;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    double ca = cost[order[a].index()], cb = cost[order[b].index()];
    if (ca != cb) return ca > cb;
    return a > b;
  });
  for (std::size_t k : idx) {
    ViewId v = order[k];
    if (s.removable(v, required)) s.deselect(v);
  }
}

void improve_swaps(CoverState& s, double required, const std::function<bool()>& stop) {
  const Instance& inst = s.instance();
  bool improved = true;
  while (improved && !stop()) {
    improved = false;
    std::vector<ViewId> sel = s.order();
    for (std::size_t a = 0; a < sel.size() && !improved && !stop(); ++a)
      for (std::size_t b = a + 1; b < sel.size() && !improved; ++b) {
        double pair_cost = inst.view_cost[sel[a].index()] + inst.view_cost[sel[b].index()];
        s.deselect(sel[a]);
        s.deselect(sel[b]);
        double deficit = required - s.covered();
        for (std::size_t j = 0; j < inst.num_views(); ++j) {
          ViewId c(static_cast<std::int32_t>(j));
          if (s.selected(c) || c == sel[a] || c == sel[b] || inst.view_cost[j] >= pair_cost) continue;
          if (s.gain(c) >= deficit) {
            s.select(c);
            improved = true;
            break;
          }
        }
        if (!improved) {
          s.select(sel[a]);
          s.select(sel[b]);
        }
      }
    if (improved) remove_redundant(s, required);
  }
}

}  // namespace vp
