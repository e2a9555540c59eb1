#include "tours/order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace vp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-12;
}  // namespace

double route_length(const DistanceMatrix& d, const std::vector<std::size_t>& r, bool closed) {
  if (r.empty()) return 0;
  double len = d[0][r[0]];
  for (std::size_t k = 1; k < r.size(); ++k) len += d[r[k - 1]][r[k]];
  if (closed) len += d[r.back()][0];
  return len;
}

std::vector<std::size_t> nearest_neighbour(const DistanceMatrix& d, const std::vector<std::size_t>& nodes) {
  std::vector<std::size_t> left = nodes, route;
  std::size_t at = 0;
  while (!left.empty()) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < left.size(); ++k)
      if (d[at][left[k]] < d[at][left[best]] - kEps) best = k;  // ties: the lower position (deterministic)
    at = left[best];
    route.push_back(at);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return route;
}

void improve_route(const DistanceMatrix& d, std::vector<std::size_t>& r, bool closed) {
  const std::size_t n = r.size();
  if (n < 2) return;
  // The route as a node sequence p[0] = start, p[1..n] = views, p[n+1] = start when closed.
  auto len = [&] { return route_length(d, r, closed); };
  bool improved = true;
  while (improved) {
    improved = false;
    // 2-opt: reverse r[i..j]. Edges (prev(i), r[i]) and (r[j], next(j)) are
    // replaced by (prev(i), r[j]) and (r[i], next(j)); an open tour has no next
    // after the last view (cost 0). Distances are symmetric.
    for (std::size_t i = 0; i + 1 < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        std::size_t a = i == 0 ? 0 : r[i - 1];
        double before = d[a][r[i]], after = d[a][r[j]];
        if (j + 1 < n) {
          before += d[r[j]][r[j + 1]];
          after += d[r[i]][r[j + 1]];
        } else if (closed) {
          before += d[r[j]][0];
          after += d[r[i]][0];
        }
        if (after < before - 1e-9) {
          std::reverse(r.begin() + static_cast<std::ptrdiff_t>(i), r.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          improved = true;
        }
      }
    // Or-opt: move a segment of 1-3 views elsewhere, possibly reversed.
    for (std::size_t seg = 1; seg <= 3 && seg < n; ++seg)
      for (std::size_t i = 0; i + seg <= n; ++i) {
        double base = len();
        std::vector<std::size_t> piece(r.begin() + static_cast<std::ptrdiff_t>(i),
                                       r.begin() + static_cast<std::ptrdiff_t>(i + seg));
        std::vector<std::size_t> rest = r;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i), rest.begin() + static_cast<std::ptrdiff_t>(i + seg));
        double best = base;
        std::vector<std::size_t> best_route;
        for (std::size_t pos = 0; pos <= rest.size(); ++pos)
          for (int rev = 0; rev < 2; ++rev) {
            if (pos == i && rev == 0) continue;
            std::vector<std::size_t> cand = rest;
            std::vector<std::size_t> p = piece;
            if (rev) std::reverse(p.begin(), p.end());
            cand.insert(cand.begin() + static_cast<std::ptrdiff_t>(pos), p.begin(), p.end());
            double l = route_length(d, cand, closed);
            if (l < best - 1e-9) {
              best = l;
              best_route = std::move(cand);
            }
          }
        if (!best_route.empty()) {
          r = std::move(best_route);
          improved = true;
        }
      }
  }
}

namespace {

// Cost of robot tour = start -> giant[a..b) (-> start when closed).
double segment_cost(const DistanceMatrix& d, const std::vector<std::size_t>& g, std::size_t a, std::size_t b,
                    bool closed, const std::vector<double>& prefix) {
  if (a == b) return 0;
  double c = d[0][g[a]] + (prefix[b - 1] - prefix[a]);
  if (closed) c += d[g[b - 1]][0];
  return c;
}

double score(const std::vector<double>& lengths, TourObjective obj) {
  if (lengths.empty()) return 0;
  return obj == TourObjective::MinMax ? *std::max_element(lengths.begin(), lengths.end())
                                      : std::accumulate(lengths.begin(), lengths.end(), 0.0);
}

}  // namespace

Ordering order_views(const DistanceMatrix& d, const OrderOptions& opt) {
  const std::size_t n = d.size() - 1;
  if (opt.robots < 1) throw std::invalid_argument("robots must be >= 1");
  std::vector<std::size_t> nodes(n);
  std::iota(nodes.begin(), nodes.end(), 1);
  const std::size_t K = static_cast<std::size_t>(opt.robots);
  // One giant tour, improved.
  std::vector<std::size_t> giant = nearest_neighbour(d, nodes);
  improve_route(d, giant, opt.closed);
  Ordering out;
  out.tours.assign(K, {});
  if (K == 1 || n == 0) {
    out.tours[0] = giant;
  } else {
    // Optimal split of the giant tour into K consecutive pieces (DP over
    // prefixes), for the chosen objective.
    std::vector<double> prefix(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) prefix[k] = prefix[k - 1] + d[giant[k - 1]][giant[k]];
    std::vector<std::vector<double>> best(K + 1, std::vector<double>(n + 1, kInf));
    std::vector<std::vector<std::size_t>> cut(K + 1, std::vector<std::size_t>(n + 1, 0));
    best[0][0] = 0;
    for (std::size_t k = 1; k <= K; ++k)
      for (std::size_t b = 0; b <= n; ++b)
        for (std::size_t a = 0; a <= b; ++a) {
          if (!std::isfinite(best[k - 1][a])) continue;
          double c = segment_cost(d, giant, a, b, opt.closed, prefix);
          double v = opt.objective == TourObjective::MinMax ? std::max(best[k - 1][a], c) : best[k - 1][a] + c;
          if (v < best[k][b] - 1e-12) {
            best[k][b] = v;
            cut[k][b] = a;
          }
        }
    std::size_t b = n;
    for (std::size_t k = K; k >= 1; --k) {
      std::size_t a = cut[k][b];
      out.tours[k - 1].assign(giant.begin() + static_cast<std::ptrdiff_t>(a),
                              giant.begin() + static_cast<std::ptrdiff_t>(b));
      b = a;
    }
  }
  auto lengths = [&] {
    std::vector<double> l;
    for (const auto& t : out.tours) l.push_back(route_length(d, t, opt.closed));
    return l;
  };
  for (auto& t : out.tours) improve_route(d, t, opt.closed);
  // Moves of one view between tours (best insertion) while the objective improves.
  if (K > 1) {
    bool improved = true;
    while (improved) {
      improved = false;
      std::vector<double> len = lengths();
      double current = score(len, opt.objective);
      for (std::size_t from = 0; from < K && !improved; ++from)
        for (std::size_t i = 0; i < out.tours[from].size() && !improved; ++i)
          for (std::size_t to = 0; to < K && !improved; ++to) {
            if (to == from) continue;
            auto src = out.tours[from];
            std::size_t v = src[i];
            src.erase(src.begin() + static_cast<std::ptrdiff_t>(i));
            for (std::size_t pos = 0; pos <= out.tours[to].size(); ++pos) {
              auto dst = out.tours[to];
              dst.insert(dst.begin() + static_cast<std::ptrdiff_t>(pos), v);
              std::vector<double> l2 = len;
              l2[from] = route_length(d, src, opt.closed);
              l2[to] = route_length(d, dst, opt.closed);
              if (score(l2, opt.objective) < current - 1e-9) {
                out.tours[from] = src;
                out.tours[to] = dst;
                improve_route(d, out.tours[from], opt.closed);
                improve_route(d, out.tours[to], opt.closed);
                improved = true;
                break;
              }
            }
          }
    }
  }
  out.lengths = lengths();
  return out;
}

std::vector<std::size_t> held_karp(const DistanceMatrix& d, bool closed) {
  const std::size_t n = d.size() - 1;
  if (n == 0) return {};
  if (n > 16) throw std::invalid_argument("held_karp: at most 16 views");
  const std::size_t full = (std::size_t{1} << n) - 1;
  // best[S][j]: shortest path from the start through the set S ending at view j+1.
  std::vector<std::vector<double>> best(full + 1, std::vector<double>(n, kInf));
  std::vector<std::vector<int>> parent(full + 1, std::vector<int>(n, -1));
  for (std::size_t j = 0; j < n; ++j) best[std::size_t{1} << j][j] = d[0][j + 1];
  for (std::size_t S = 1; S <= full; ++S)
    for (std::size_t j = 0; j < n; ++j) {
      if (!(S >> j & 1) || !std::isfinite(best[S][j])) continue;
      for (std::size_t k = 0; k < n; ++k) {
        if (S >> k & 1) continue;
        std::size_t T = S | (std::size_t{1} << k);
        double v = best[S][j] + d[j + 1][k + 1];
        if (v < best[T][k]) {
          best[T][k] = v;
          parent[T][k] = static_cast<int>(j);
        }
      }
    }
  std::size_t end = 0;
  double bestv = kInf;
  for (std::size_t j = 0; j < n; ++j) {
    double v = best[full][j] + (closed ? d[j + 1][0] : 0.0);
    if (v < bestv) {
      bestv = v;
      end = j;
    }
  }
  std::vector<std::size_t> route;
  std::size_t S = full;
  int j = static_cast<int>(end);
  while (j >= 0) {
    route.push_back(static_cast<std::size_t>(j) + 1);
    int p = parent[S][static_cast<std::size_t>(j)];
    S &= ~(std::size_t{1} << j);
    j = p;
  }
  std::reverse(route.begin(), route.end());
  return route;
}

}  // namespace vp
