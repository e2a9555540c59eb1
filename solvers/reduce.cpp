#include "solvers/reduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <span>
#include <unordered_map>

namespace vp {

Reduction identity_reduction(const Instance&) { return {}; }

namespace {
constexpr std::int64_t kDominanceBudget = 20'000'000;           // element comparisons per list-based pass
constexpr std::int64_t kBitsetDominanceBudget = 4'000'000'000;  // membership tests per bitset pass
constexpr std::size_t kBitsetBytes = std::size_t(512) << 20;    // bitset passes up to this much memory

// A family of sorted integer lists in one array (CSR): rows of view ids, or
// columns of row ids.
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
    for (auto x : lists[r])
      t.items[static_cast<std::size_t>(at[static_cast<std::size_t>(x)]++)] = static_cast<std::int32_t>(r);
  return t;
}

// One bitset per list over `universe` bits, for subset tests that stop at the
// first missing element.
class Bitsets {
 public:
  Bitsets(const Lists& lists, std::size_t universe) : words_((universe + 63) / 64), bits_(lists.size() * words_, 0) {
    for (std::size_t r = 0; r < lists.size(); ++r)
      for (auto x : lists[r]) bits_[r * words_ + static_cast<std::size_t>(x) / 64] |= std::uint64_t(1) << (x % 64);
  }
  static bool fits(std::size_t count, std::size_t universe) {
    return count * ((universe + 63) / 64) * 8 <= kBitsetBytes;
  }
  bool contains(std::size_t r, std::int32_t x) const {
    return (bits_[r * words_ + static_cast<std::size_t>(x) / 64] >> (x % 64)) & 1;
  }
  bool includes(std::size_t r, std::span<const std::int32_t> items) const {
    for (auto x : items)
      if (!contains(r, x)) return false;
    return true;
  }

 private:
  std::size_t words_;
  std::vector<std::uint64_t> bits_;
};

bool subset(std::span<const std::int32_t> a, std::span<const std::int32_t> b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

std::uint64_t hash_views(std::span<const ViewId> vs) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ vs.size();
  for (ViewId v : vs) h = (h ^ static_cast<std::uint32_t>(v.value())) * 0x100000001b3ULL;
  return h;
}

struct Rows {
  Lists lists;                  // view ids of each distinct row
  std::vector<double> weights;  // summed face weights
};

// Rows as sorted view lists, merged by identical content (first occurrence
// order, so the reduced instance is deterministic). Equal hashes chain through
// `next`; a merge needs equal lists, not only equal hashes.
Rows merge_identical_rows(const Instance& inst, std::vector<std::int32_t>& row_of_face) {
  const std::size_t m = inst.num_faces();
  Rows rows;
  std::unordered_map<std::uint64_t, std::int32_t> first_with;
  first_with.reserve(m);
  std::vector<std::int32_t> next;
  rows.lists.items.reserve(inst.nnz());
  rows.lists.offsets.reserve(m + 1);
  rows.weights.reserve(m);
  next.reserve(m);
  row_of_face.assign(m, -1);
  for (std::size_t i = 0; i < m; ++i) {
    auto vs = inst.views_of(FaceId(static_cast<std::int32_t>(i)));
    if (vs.empty()) continue;
    auto [it, inserted] = first_with.try_emplace(hash_views(vs), -1);
    std::int32_t r = it->second;
    while (r >= 0 && !std::equal(vs.begin(), vs.end(), rows.lists[static_cast<std::size_t>(r)].begin(),
                                 rows.lists[static_cast<std::size_t>(r)].end(),
                                 [](ViewId a, std::int32_t b) { return a.value() == b; }))
      r = next[static_cast<std::size_t>(r)];
    if (r < 0) {
      r = static_cast<std::int32_t>(rows.lists.size());
      for (ViewId v : vs) rows.lists.items.push_back(v.value());
      rows.lists.close();
      rows.weights.push_back(0.0);
      next.push_back(it->second);
      it->second = r;
    }
    rows.weights[static_cast<std::size_t>(r)] += inst.face_weight[i];
    row_of_face[i] = r;
  }
  return rows;
}

// Marks rows that contain every view of another row (full cover only). Rows
// are visited shortest first; the supersets of row k all contain k's rarest
// view, so only that view's rows are tested. A dominated k needs no visit: its
// dominator dominates k's supersets too and was visited earlier (equal rows
// are merged already, so a strict subset is strictly shorter).
std::vector<char> dominated_rows(const Lists& rows, std::size_t n, ReductionStats& stats) {
  const Lists rows_of_view = transpose(rows, n);
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return rows.length(a) < rows.length(b); });
  std::vector<char> dead(rows.size(), 0);
  const bool bitsets = Bitsets::fits(rows.size(), n);
  const Bitsets bits = bitsets ? Bitsets(rows, n) : Bitsets(Lists{}, 0);
  // Bitset tests cost one membership test a view of row k (at most), list
  // tests a merge of both rows: each has its budget, so a huge instance stops
  // early (stats.complete = false) instead of spending minutes here.
  std::int64_t budget = bitsets ? kBitsetDominanceBudget : kDominanceBudget;
  for (std::size_t k : order) {
    if (budget <= 0) {
      stats.complete = false;
      break;
    }
    if (dead[k]) continue;
    const auto rk = rows[k];
    auto rare = *std::min_element(rk.begin(), rk.end(), [&](auto a, auto b) {
      return rows_of_view.length(static_cast<std::size_t>(a)) < rows_of_view.length(static_cast<std::size_t>(b));
    });
    for (auto i : rows_of_view[static_cast<std::size_t>(rare)]) {
      const auto ri = static_cast<std::size_t>(i);
      if (ri == k || dead[ri] || rows.length(ri) <= rows.length(k)) continue;
      bool sub;
      if (bitsets) {
        budget -= static_cast<std::int64_t>(rk.size());
        sub = bits.includes(ri, rk);
      } else {
        budget -= static_cast<std::int64_t>(rows.length(ri));
        sub = subset(rk, rows[ri]);
      }
      if (sub) {
        dead[ri] = 1;
        ++stats.rows_dominated;
      }
    }
  }
  return dead;
}

Rows drop_rows(const Rows& rows, const std::vector<char>& dead, std::vector<std::int32_t>& row_of_face) {
  Rows live;
  std::vector<std::int32_t> renumber(rows.lists.size(), -1);
  live.lists.items.reserve(rows.lists.items.size());
  for (std::size_t r = 0; r < rows.lists.size(); ++r)
    if (!dead[r]) {
      renumber[r] = static_cast<std::int32_t>(live.lists.size());
      live.lists.items.insert(live.lists.items.end(), rows.lists[r].begin(), rows.lists[r].end());
      live.lists.close();
      live.weights.push_back(rows.weights[r]);
    }
  for (auto& r : row_of_face)
    if (r >= 0) r = renumber[static_cast<std::size_t>(r)];
  return live;
}

// Marks views whose rows are a subset of a view's with no greater cost
// (identical columns of equal cost keep the lower id). A dominating column
// covers j's first row, so only that row's views are candidates.
std::vector<char> dominated_columns(const Lists& rows, const Lists& cols, const std::vector<double>& cost,
                                    ReductionStats& stats) {
  const std::size_t n = cols.size();
  std::vector<char> keep(n, 1);
  const bool bitsets = Bitsets::fits(n, rows.size());
  const Bitsets bits = bitsets ? Bitsets(cols, rows.size()) : Bitsets(Lists{}, 0);
  std::int64_t budget = kDominanceBudget;
  for (std::size_t j = 0; j < n; ++j) {
    if (cols.length(j) == 0) {
      keep[j] = 0;
      ++stats.cols_empty;
      continue;
    }
    for (auto v : rows[static_cast<std::size_t>(cols[j][0])]) {
      auto k = static_cast<std::size_t>(v);
      if (k == j || !keep[k] || cost[k] > cost[j] || cols.length(k) < cols.length(j)) continue;
      const bool equal = cols.length(k) == cols.length(j) && cost[k] == cost[j];
      if (equal && k > j) continue;
      bool sub;
      if (bitsets) {
        sub = bits.includes(k, cols[j]);
      } else {
        budget -= static_cast<std::int64_t>(cols.length(k));
        if (budget <= 0) stats.complete = false;
        sub = budget > 0 && subset(cols[j], cols[k]);
      }
      if (sub) {
        keep[j] = 0;
        ++stats.cols_dominated;
        break;
      }
    }
  }
  return keep;
}
}  // namespace

namespace {
// One pass of every reduction.
Reduction reduce_once(const Instance& inst, double rcc) {
  const std::size_t n = inst.num_views();
  Reduction red;
  red.stats.views = n;
  red.stats.coverable_faces = inst.num_coverable();
  Rows rows = merge_identical_rows(inst, red.row_of_face);
  red.stats.rows_merged = rows.lists.size();
  if (rcc >= 1.0) rows = drop_rows(rows, dominated_rows(rows.lists, n, red.stats), red.row_of_face);
  const Lists cols = transpose(rows.lists, n);  // per view: the rows it covers
  std::vector<char> keep(n, 1);
  if (rcc >= 1.0) {
    keep = dominated_columns(rows.lists, cols, inst.view_cost, red.stats);
  } else {
    for (std::size_t j = 0; j < n; ++j)
      if (cols.length(j) == 0) {
        keep[j] = 0;
        ++red.stats.cols_empty;
      }
  }
  auto out = std::make_unique<Instance>();
  out->name = inst.name + " (reduced)";
  out->set_faces.reserve(cols.items.size());
  for (std::size_t j = 0; j < n; ++j)
    if (keep[j]) {
      red.view_map.push_back(ViewId(static_cast<std::int32_t>(j)));
      out->view_cost.push_back(inst.view_cost[j]);
      for (auto r : cols[j]) out->set_faces.push_back(FaceId(r));
      out->set_offsets.push_back(static_cast<std::int64_t>(out->set_faces.size()));
    }
  out->face_weight = std::move(rows.weights);
  out->finalize("reduction");
  red.reduced = std::move(out);
  return red;
}
}  // namespace

// At full cover a removed column can make rows identical or dominated, and a
// removed row columns dominated: the passes repeat until a pass removes no
// column (the reductions of CFT, Caprara, Fischetti & Toth 1999, to their
// fixpoint). The maps of the passes compose.
double reduction_bytes(const Instance& inst) {
  return 16.0 * static_cast<double>(inst.nnz()) + 100.0 * static_cast<double>(inst.num_faces());
}

Reduction reduce_instance(const Instance& inst, double rcc) {
  const auto t0 = std::chrono::steady_clock::now();
  Reduction red = reduce_once(inst, rcc);
  for (std::size_t removed = red.stats.views - red.reduced->num_views(); rcc >= 1.0 && removed > 0;) {
    Reduction next = reduce_once(*red.reduced, rcc);
    removed = next.stats.views - next.reduced->num_views();
    if (removed == 0 && next.stats.rows_dominated == 0 && next.stats.rows_merged == red.reduced->num_faces()) break;
    for (auto& v : next.view_map) v = red.view_map[v.index()];
    for (auto& r : red.row_of_face)
      if (r >= 0) r = next.row_of_face[static_cast<std::size_t>(r)];
    red.stats.rows_dominated += next.stats.rows_dominated + (red.reduced->num_faces() - next.stats.rows_merged);
    red.stats.cols_dominated += next.stats.cols_dominated;
    red.stats.cols_empty += next.stats.cols_empty;
    red.stats.complete = red.stats.complete && next.stats.complete;
    red.view_map = std::move(next.view_map);
    red.reduced = std::move(next.reduced);
  }
  red.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  red.summary = fmt::format(
      "{} coverable faces merged into {} distinct rows, {} dominated rows and {} dominated "
      "columns removed{}",
      inst.num_coverable(), red.stats.rows_merged, red.stats.rows_dominated, red.stats.cols_dominated,
      red.stats.complete ? "" : " (dominance stopped by its budget)");
  red.reduced->name = inst.name + " (reduced)";
  return red;
}

std::vector<double> Reduction::lift_multipliers(const Instance& original, const std::vector<double>& reduced_u) const {
  if (!reduced) return reduced_u;
  const std::size_t rows = reduced->num_faces();
  std::vector<double> row_weight(rows, 0.0);
  std::vector<std::size_t> row_faces(rows, 0);
  for (std::size_t i = 0; i < row_of_face.size(); ++i)
    if (row_of_face[i] >= 0) {
      row_weight[static_cast<std::size_t>(row_of_face[i])] += original.face_weight[i];
      ++row_faces[static_cast<std::size_t>(row_of_face[i])];
    }
  std::vector<double> u(original.num_faces(), 0.0);
  for (std::size_t i = 0; i < row_of_face.size(); ++i) {
    if (row_of_face[i] < 0) continue;
    const auto r = static_cast<std::size_t>(row_of_face[i]);
    u[i] = row_weight[r] > 0 ? reduced_u[r] * original.face_weight[i] / row_weight[r]
                             : reduced_u[r] / static_cast<double>(row_faces[r]);
  }
  return u;
}

}  // namespace vp
