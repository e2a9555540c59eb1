// RL training speed on the ~300-view knot instance (25 600 faces): seconds per
// learning episode for each agent, split into the NBV/environment part and the
// rest (network forward passes, traces, updates), over a fixed number of
// episodes (Kaba §6 settings: 200 hidden units, alpha 0.01, traces 0.5,
// Lambda = {0, 1}, rcc 1). The paper reports 0.51 / 0.50 / 1.12 s per episode.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>

#include "bench_common.hpp"
#include "solution/verify.hpp"
#include "solvers/rl/rl.hpp"

namespace {
using namespace vp;

const Instance& knot() { return bench::knot_instance(); }

void BM_RlEpisodes(benchmark::State& state) {
  const Instance& inst = knot();
  const auto kind = static_cast<rl::AgentKind>(state.range(0));
  const std::int64_t episodes = state.range(1);
  double per_episode = 0, nbv_per_episode = 0, misses = 0;
  for (auto _ : state) {
    rl::ViewPlanningEnv env(inst, {0.0, 1.0}, inst.coverable_weight() * (1 - kCoverageTolerance), 1);
    rl::AgentConfig cfg;
    rl::Agent agent(kind, env, cfg);
    std::mt19937_64 rng(1);
    for (std::int64_t e = 0; e < episodes; ++e) {
      double eps = kind == rl::AgentKind::WatkinsQ && e < episodes / 2 ? 0.1 : 0.0;
      agent.episode(static_cast<std::int32_t>(rng() % inst.num_views()), eps, rng);
    }
    per_episode = agent.seconds() / static_cast<double>(episodes);
    nbv_per_episode = env.nbv_seconds() / static_cast<double>(episodes);
    misses = static_cast<double>(env.misses());
  }
  state.SetLabel(rl::to_string(kind));
  state.counters["ms/episode"] = per_episode * 1e3;
  state.counters["nbv ms/episode"] = nbv_per_episode * 1e3;
  state.counters["network ms/episode"] = (per_episode - nbv_per_episode) * 1e3;
  state.counters["nbv misses"] = misses;
}

BENCHMARK(BM_RlEpisodes)
    ->ArgsProduct({{0, 1, 2}, {2000, 20000, 100000}})  // 100 000: the §6 run length
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
// Episodes to convergence: views per episode averaged over blocks of 500
// episodes; converged at the first block within 0.05 views of the best block
// (where Kaba Fig. 6's curve flattens).
void BM_RlEpisodesToConvergence(benchmark::State& state) {
  const Instance& inst = knot();
  const auto kind = static_cast<rl::AgentKind>(state.range(0));
  const std::int64_t episodes = state.range(1), block = 500;
  std::vector<double> means;
  for (auto _ : state) {
    rl::ViewPlanningEnv env(inst, {0.0, 1.0}, inst.coverable_weight() * (1 - kCoverageTolerance), 1);
    rl::AgentConfig cfg;
    rl::Agent agent(kind, env, cfg);
    std::mt19937_64 rng(1);
    means.clear();
    double sum = 0;
    for (std::int64_t e = 0; e < episodes; ++e) {
      double eps = kind == rl::AgentKind::WatkinsQ && e < episodes / 2 ? 0.1 : 0.0;
      sum += static_cast<double>(agent.episode(static_cast<std::int32_t>(rng() % inst.num_views()), eps, rng));
      if ((e + 1) % block == 0) {
        means.push_back(sum / block);
        sum = 0;
      }
    }
  }
  // The first block whose mean is within 0.05 views of the best block's.
  std::size_t converged = 0;
  double best = means.empty() ? 0 : *std::min_element(means.begin(), means.end());
  while (converged + 1 < means.size() && means[converged] > best + 0.05) ++converged;
  state.SetLabel(rl::to_string(kind));
  state.counters["episodes_to_convergence"] = static_cast<double>((converged + 1) * block);
  state.counters["first_block_views"] = means.empty() ? 0 : means.front();
  state.counters["final_block_views"] = means.empty() ? 0 : means.back();
  state.counters["best_block_views"] = best;
}

BENCHMARK(BM_RlEpisodesToConvergence)
    ->ArgsProduct({{0, 1, 2}, {20000}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
