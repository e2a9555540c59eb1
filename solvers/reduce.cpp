#include "solvers/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <span>
#include <unordered_map>

namespace vp {

Reduction identity_reduction(const Instance&) { return {}; }

namespace {
constexpr std::int64_t kDominanceBudget = 20'000'000;  // element comparisons per pass

// A family of sorted integer lists in one array (CSR): rows of view ids, or
// columns of row ids. Flat: with a vector per row (10^4-10^5 rows) the
// knot's reduction took 90-250 ms, now ~30 ms.
struct Lists {
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> items;
  std::size_t size() const { return offsets.size() - 1; }
  std::span<const std::int32_t> operator[](std::size_t r) const {
    return {items.data() + offsets[r], items.data() + offsets[r + 1]};
  }
  std::size_t length(std::size_t r) const { return static_cast<std::size_t>(offsets[r + 1] - offsets[r]); }
  void close() { offsets.push_back(static_cast<std::int64_t>(items.size())); }
};

// The transpose of `lists` over `n` targets: for each target, the lists that
// hold it, in increasing order.
Lists transpose(const Lists& lists, std::size_t n) {
  Lists t;
  t.offsets.assign(n + 1, 0);
  for (auto x : lists.items) ++t.offsets[static_cast<std::size_t>(x) + 1];
  for (std::size_t j = 0; j < n; ++j) t.offsets[j + 1] += t.offsets[j];
  t.items.resize(lists.items.size());
  std::vector<std::int64_t> at(t.offsets.begin(), t.offsets.end() - 1);
  for (std::size_t r = 0; r < lists.size(); ++r)
    for (auto x : lists[r]) t.items[static_cast<std::size_t>(at[static_cast<std::size_t>(x)]++)] = static_cast<std::int32_t>(r);
  return t;
}

// Is sorted a a subset of sorted b?
bool subset(std::span<const std::int32_t> a, std::span<const std::int32_t> b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

std::uint64_t hash_views(std::span<const ViewId> vs) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ vs.size();
  for (ViewId v : vs) h = (h ^ static_cast<std::uint32_t>(v.value())) * 0x100000001b3ULL;
  return h;
}
}  // namespace

Reduction reduce_instance(const Instance& inst, double rcc) {
  const std::size_t n = inst.num_views(), m = inst.num_faces();
  // Rows as sorted view lists, merged by identical content (first occurrence
  // order, so the reduced instance is deterministic). Equal hashes chain
  // through `next`; a merge needs equal lists, not only equal hashes.
  Lists rows;
  std::vector<double> weights;
  std::unordered_map<std::uint64_t, std::int32_t> first_with;
  first_with.reserve(m);
  std::vector<std::int32_t> next;
  // Sized once: growing these arrays copied them over and over (a sixth of
  // the reduction's time on the bunny).
  rows.items.reserve(inst.nnz());
  rows.offsets.reserve(m + 1);
  weights.reserve(m);
  next.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    auto vs = inst.views_of(FaceId(static_cast<std::int32_t>(i)));
    if (vs.empty()) continue;
    auto [it, inserted] = first_with.try_emplace(hash_views(vs), -1);
    std::int32_t r = it->second;
    while (r >= 0 && !std::equal(vs.begin(), vs.end(), rows[static_cast<std::size_t>(r)].begin(),
                                 rows[static_cast<std::size_t>(r)].end(),
                                 [](ViewId a, std::int32_t b) { return a.value() == b; }))
      r = next[static_cast<std::size_t>(r)];
    if (r < 0) {
      r = static_cast<std::int32_t>(rows.size());
      for (ViewId v : vs) rows.items.push_back(v.value());
      rows.close();
      weights.push_back(0.0);
      next.push_back(it->second);
      it->second = r;
    }
    weights[static_cast<std::size_t>(r)] += inst.face_weight[i];
  }
  const std::size_t rows_merged = rows.size();
  std::size_t rows_dominated = 0, cols_dominated = 0;
  std::vector<char> keep_col(n, 1);
  if (rcc >= 1.0) {
    // Dominated rows: i is implied by a smaller row k with views(k) subset of views(i).
    const Lists rows_of_view = transpose(rows, n);
    std::vector<std::size_t> order(rows.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return rows.length(a) < rows.length(b); });
    std::vector<char> dead(rows.size(), 0);
    // Dominance checks are quadratic in the worst case: a work budget keeps the
    // reduction cheap next to solving (stopping early is still exact).
    std::int64_t budget = kDominanceBudget;
    for (std::size_t k : order) {
      if (budget <= 0) break;
      if (dead[k]) continue;
      // Supersets of row k all contain its rarest view.
      const auto rk = rows[k];
      auto rare = *std::min_element(rk.begin(), rk.end(), [&](auto a, auto b) {
        return rows_of_view.length(static_cast<std::size_t>(a)) < rows_of_view.length(static_cast<std::size_t>(b));
      });
      for (auto i : rows_of_view[static_cast<std::size_t>(rare)]) {
        const auto ri = static_cast<std::size_t>(i);
        if (ri == k || dead[ri] || rows.length(ri) <= rows.length(k)) continue;  // equal rows were merged already
        budget -= static_cast<std::int64_t>(rows.length(ri));
        if (subset(rk, rows[ri])) {
          dead[ri] = 1;
          ++rows_dominated;
        }
      }
    }
    Lists live;
    std::vector<double> live_w;
    live.items.reserve(rows.items.size());
    live.offsets.reserve(rows.size() + 1);
    live_w.reserve(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (!dead[r]) {
        live.items.insert(live.items.end(), rows[r].begin(), rows[r].end());
        live.close();
        live_w.push_back(weights[r]);
      }
    rows = std::move(live);
    weights = std::move(live_w);
  }
  const Lists cols = transpose(rows, n);  // per view: the rows it covers
  if (rcc >= 1.0) {
    // Dominated columns on the remaining rows.
    std::int64_t budget = kDominanceBudget;
    for (std::size_t j = 0; j < n; ++j) {
      if (cols.length(j) == 0) {
        keep_col[j] = 0;
        continue;
      }
      for (auto v : rows[static_cast<std::size_t>(cols[j][0])]) {  // a dominating column covers j's first row
        auto k = static_cast<std::size_t>(v);
        if (k == j || !keep_col[k] || inst.view_cost[k] > inst.view_cost[j]) continue;
        if (cols.length(k) < cols.length(j)) continue;
        bool equal = cols.length(k) == cols.length(j) && inst.view_cost[k] == inst.view_cost[j];
        if (equal && k > j) continue;  // identical columns: keep the lower id
        budget -= static_cast<std::int64_t>(cols.length(k));
        if (budget > 0 && subset(cols[j], cols[k])) {
          keep_col[j] = 0;
          ++cols_dominated;
          break;
        }
      }
    }
  }
  Reduction red;
  auto out = std::make_unique<Instance>();
  out->name = inst.name + " (reduced)";
  out->set_faces.reserve(cols.items.size());
  out->set_offsets.reserve(n + 1);
  out->view_cost.reserve(n);
  for (std::size_t j = 0; j < n; ++j)
    if (keep_col[j] && cols.length(j) > 0) {
      red.view_map.push_back(ViewId(static_cast<std::int32_t>(j)));
      out->view_cost.push_back(inst.view_cost[j]);
      for (auto r : cols[j]) out->set_faces.push_back(FaceId(r));
      out->set_offsets.push_back(static_cast<std::int64_t>(out->set_faces.size()));
    }
  out->face_weight = std::move(weights);
  out->finalize("reduction");
  red.summary = fmt::format("{} coverable faces merged into {} distinct rows, {} dominated rows and {} dominated "
                            "columns removed",
                            inst.num_coverable(), rows_merged, rows_dominated, cols_dominated);
  red.reduced = std::move(out);
  return red;
}

}  // namespace vp
