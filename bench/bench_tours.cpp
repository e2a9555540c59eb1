// Tours: visit-order quality against the exact optimum (Held-Karp) on random
// points (docs/performance.md: target <= 2 % mean gap), ordering time for
// larger tours, and the cost of planning every pairwise path of a greedy
// solution on the embedded knot (300 sphere views).
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>

#include "bench_common.hpp"
#include "solvers/solver.hpp"
#include "tours/order.hpp"
#include "tours/tour.hpp"

namespace {

using namespace vp;

DistanceMatrix random_points(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<Vec3> p(n + 1);
  for (auto& q : p) q = Vec3(u(rng), u(rng), u(rng));
  DistanceMatrix d(n + 1, std::vector<double>(n + 1));
  for (std::size_t i = 0; i <= n; ++i)
    for (std::size_t j = 0; j <= n; ++j) d[i][j] = (p[i] - p[j]).norm();
  return d;
}

// Gap of the heuristic and of nearest neighbour alone to the optimum, over
// 200 random instances of n views (open tours; closed with arg 1).
void BM_OrderGapToOptimum(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool closed = state.range(1) != 0;
  double gap = 0, nn_gap = 0, worst = 0;
  int count = 0;
  for (auto _ : state) {
    std::mt19937 rng(1);
    gap = nn_gap = worst = 0;
    count = 0;
    for (int t = 0; t < 200; ++t) {
      DistanceMatrix d = random_points(rng, n);
      OrderOptions oo;
      oo.closed = closed;
      double h = order_views(d, oo).lengths[0];
      std::vector<std::size_t> all(n);
      std::iota(all.begin(), all.end(), 1);
      double nn = route_length(d, nearest_neighbour(d, all), closed);
      double opt = route_length(d, held_karp(d, closed), closed);
      gap += (h - opt) / opt;
      nn_gap += (nn - opt) / opt;
      worst = std::max(worst, (h - opt) / opt);
      ++count;
    }
  }
  state.counters["mean_gap_pct"] = 100 * gap / count;
  state.counters["worst_gap_pct"] = 100 * worst;
  state.counters["nn_mean_gap_pct"] = 100 * nn_gap / count;
}
BENCHMARK(BM_OrderGapToOptimum)
    ->Args({8, 0})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_OrderViews(benchmark::State& state) {
  std::mt19937 rng(2);
  DistanceMatrix d = random_points(rng, static_cast<std::size_t>(state.range(0)));
  OrderOptions oo;
  oo.robots = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(order_views(d, oo));
}
BENCHMARK(BM_OrderViews)->Args({30, 1})->Args({100, 1})->Args({100, 3})->Unit(benchmark::kMillisecond);

// Every pairwise path among a greedy solution's views on the knot.
void BM_PlanKnotGreedyTour(benchmark::State& state) {
  const Instance& inst = bench::knot_instance();
  RunOptions ro;
  ro.solver = "greedy";
  ro.rcc = 0.99;
  Solution sol = run_solver(inst, "knot", ro);
  TourPlan plan;
  for (auto _ : state) {
    TourSettings ts;
    ts.robots = static_cast<int>(state.range(0));
    plan = plan_tours(inst, sol, "knot", "greedy", ts);
  }
  state.counters["views"] = static_cast<double>(sol.selected.size());
  state.counters["queries"] = static_cast<double>(plan.queries);
  state.counters["planned"] = static_cast<double>(plan.planned);
  state.counters["length"] = plan.total_length;
  state.counters["nn_length"] = plan.nn_length;
}
BENCHMARK(BM_PlanKnotGreedyTour)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
