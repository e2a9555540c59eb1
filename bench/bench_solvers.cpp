// Solver speed on a ~300-view knot instance: greedy and lambda-greedy full runs
// beside one pass over the instance's nonzeros (the floor any constructive
// heuristic pays), measured in the same binary.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_common.hpp"
#include "solvers/boundary.hpp"
#include "solvers/solvers.hpp"

namespace {
using namespace vp;

const Instance& knot() { return bench::knot_instance(); }

void BM_NonzeroPass(benchmark::State& state) {
  const Instance& inst = knot();
  for (auto _ : state) {
    double s = 0;
    for (std::size_t j = 0; j < inst.num_views(); ++j)
      for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) s += inst.face_weight[f.index()];
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(std::to_string(inst.nnz()) + " nonzeros");
}

void BM_Greedy(benchmark::State& state) {
  const Instance& inst = knot();
  double required = state.range(0) / 100.0 * inst.coverable_weight() * (1 - 1e-9);
  std::size_t views = 0;
  for (auto _ : state) {
    CoverState s(inst);
    greedy_order(inst, required, s);
    remove_redundant(s, required);
    views = s.order().size();
  }
  state.counters["views"] = static_cast<double>(views);
}

void BM_LambdaGreedy(benchmark::State& state) {
  const Instance& inst = knot();
  double required = state.range(0) / 100.0 * inst.coverable_weight() * (1 - 1e-9);
  std::size_t views = 0;
  for (auto _ : state) {
    BoundaryCover bc(inst);
    while (!bc.meets(required)) {
      ViewId v = bc.nbv(1.0);
      if (v.value() < 0) break;
      bc.select(v);
    }
    views = bc.order().size();
  }
  state.counters["views"] = static_cast<double>(views);
}

// The two halves of a lambda-greedy run: the per-instance set-up (symmetric
// differences, the empty state's gains; paid once by the RL agents) and the
// selection loop from a reset state.
void BM_LambdaGreedySetup(benchmark::State& state) {
  const Instance& inst = knot();
  for (auto _ : state) {
    BoundaryCover bc(inst);
    benchmark::DoNotOptimize(bc.order().data());
  }
}

void BM_LambdaGreedyLoop(benchmark::State& state) {
  const Instance& inst = knot();
  double required = state.range(0) / 100.0 * inst.coverable_weight() * (1 - 1e-9);
  BoundaryCover bc(inst);
  std::size_t views = 0;
  for (auto _ : state) {
    bc.reset();
    while (!bc.meets(required)) {
      ViewId v = bc.nbv(1.0);
      if (v.value() < 0) break;
      bc.select(v);
    }
    views = bc.order().size();
  }
  state.counters["views"] = static_cast<double>(views);
}

BENCHMARK(BM_NonzeroPass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Greedy)->Arg(100)->Arg(99)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedy)->Arg(100)->Arg(99)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedySetup)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedyLoop)->Arg(100)->Arg(99)->Unit(benchmark::kMicrosecond);
}  // namespace

BENCHMARK_MAIN();
