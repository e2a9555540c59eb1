#include "solvers/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <unordered_map>
#include <numeric>

namespace vp {

Reduction identity_reduction(const Instance&) { return {}; }

namespace {
constexpr std::int64_t kDominanceBudget = 20'000'000;  // element comparisons per pass

// Is sorted a a subset of sorted b?
template <class T>
bool subset(const std::vector<T>& a, const std::vector<T>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}
}  // namespace

Reduction reduce_instance(const Instance& inst, double rcc) {
  const std::size_t n = inst.num_views(), m = inst.num_faces();
  // Rows as sorted view lists, merged by identical content (first occurrence
  // order, so the reduced instance is deterministic).
  struct VecHash {
    std::size_t operator()(const std::vector<std::int32_t>& v) const noexcept {
      std::size_t h = 1469598103934665603ULL;
      for (auto x : v) h = (h ^ static_cast<std::size_t>(x)) * 1099511628211ULL;
      return h;
    }
  };
  std::unordered_map<std::vector<std::int32_t>, std::size_t, VecHash> index;
  std::vector<std::vector<std::int32_t>> rows;
  std::vector<double> weights;
  for (std::size_t i = 0; i < m; ++i) {
    auto vs = inst.views_of(FaceId(static_cast<std::int32_t>(i)));
    if (vs.empty()) continue;
    std::vector<std::int32_t> key;
    key.reserve(vs.size());
    for (ViewId v : vs) key.push_back(v.value());
    auto [it, inserted] = index.try_emplace(key, rows.size());
    if (inserted) {
      rows.push_back(std::move(key));
      weights.push_back(0.0);
    }
    weights[it->second] += inst.face_weight[i];
  }
  const std::size_t rows_merged = rows.size();
  std::size_t rows_dominated = 0, cols_dominated = 0;
  std::vector<char> keep_col(n, 1);

  if (rcc >= 1.0) {
    // Dominated rows: i is implied by a smaller row k with views(k) subset of views(i).
    std::vector<std::vector<std::int32_t>> rows_of_view(n);
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (auto v : rows[r]) rows_of_view[v].push_back(static_cast<std::int32_t>(r));
    std::vector<std::size_t> order(rows.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return rows[a].size() < rows[b].size(); });
    std::vector<char> dead(rows.size(), 0);
    // Dominance checks are quadratic in the worst case: a work budget keeps the
    // reduction cheap next to solving (stopping early is still exact).
    std::int64_t budget = kDominanceBudget;
    for (std::size_t k : order) {
      if (budget <= 0) break;
      if (dead[k]) continue;
      // Supersets of row k all contain its rarest view.
      auto rare = *std::min_element(rows[k].begin(), rows[k].end(),
                                    [&](auto a, auto b) { return rows_of_view[a].size() < rows_of_view[b].size(); });
      for (auto i : rows_of_view[rare]) {
        if (static_cast<std::size_t>(i) == k || dead[i] || rows[i].size() < rows[k].size()) continue;
        if (rows[i].size() == rows[k].size()) continue;  // equal rows were merged already
        budget -= static_cast<std::int64_t>(rows[i].size());
        if (subset(rows[k], rows[i])) {
          dead[i] = 1;
          ++rows_dominated;
        }
      }
    }
    std::vector<std::vector<std::int32_t>> kept_rows;
    std::vector<double> kept_w;
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (!dead[r]) {
        kept_rows.push_back(std::move(rows[r]));
        kept_w.push_back(weights[r]);
      }
    rows = std::move(kept_rows);
    weights = std::move(kept_w);

    // Dominated columns on the remaining rows.
    std::vector<std::vector<std::int32_t>> cols(n);
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (auto v : rows[r]) cols[v].push_back(static_cast<std::int32_t>(r));
    budget = kDominanceBudget;
    for (std::size_t j = 0; j < n; ++j) {
      if (cols[j].empty()) {
        keep_col[j] = 0;
        continue;
      }
      for (auto v : rows[cols[j][0]]) {  // a dominating column covers j's first row
        auto k = static_cast<std::size_t>(v);
        if (k == j || !keep_col[k] || inst.view_cost[k] > inst.view_cost[j]) continue;
        if (cols[k].size() < cols[j].size()) continue;
        bool equal = cols[k].size() == cols[j].size() && inst.view_cost[k] == inst.view_cost[j];
        if (equal && k > j) continue;  // identical columns: keep the lower id
        budget -= static_cast<std::int64_t>(cols[k].size());
        if (budget > 0 && subset(cols[j], cols[k])) {
          keep_col[j] = 0;
          ++cols_dominated;
          break;
        }
      }
    }
  }
  Reduction red;
  std::vector<std::int32_t> new_id(n, -1);
  auto out = std::make_unique<Instance>();
  out->name = inst.name + " (reduced)";
  for (std::size_t j = 0; j < n; ++j)
    if (keep_col[j] && !inst.faces_of(ViewId(static_cast<std::int32_t>(j))).empty()) {
      new_id[j] = static_cast<std::int32_t>(red.view_map.size());
      red.view_map.push_back(ViewId(static_cast<std::int32_t>(j)));
      out->view_cost.push_back(inst.view_cost[j]);
    }
  std::vector<std::vector<FaceId>> sets(red.view_map.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (auto v : rows[r])
      if (new_id[v] >= 0) sets[new_id[v]].push_back(FaceId(static_cast<std::int32_t>(r)));
  out->face_weight = weights;
  for (auto& s : sets) {
    out->set_faces.insert(out->set_faces.end(), s.begin(), s.end());
    out->set_offsets.push_back(static_cast<std::int64_t>(out->set_faces.size()));
  }
  out->finalize("reduction");
  red.summary = fmt::format("{} coverable faces merged into {} distinct rows, {} dominated rows and {} dominated "
                            "columns removed",
                            inst.num_coverable(), rows_merged, rows_dominated, cols_dominated);
  red.reduced = std::move(out);
  return red;
}

}  // namespace vp
