// Exploration (Tamassia et al.): the descriptor update of one observation,
// the cost per candidate pose evaluated, and full 400 m single-robot runs on
// the embedded city and on Trafalgar-21 (../shared/data/bal, skipped when
// absent). docs/performance.md records the figures.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>

#include "explore/explorer.hpp"
#include "mesh/scenes.hpp"

namespace {

using namespace vp;

ExploreScene& city() {
  static std::unique_ptr<ExploreScene> sc;
  if (!sc) {
    TriMesh m = make_scene("city");
    PointCloud pc = sample_facades(m, 0.5, 1, "scene:city");
    PrepareOptions po;
    po.align = false;
    po.clip_percent = 0;
    PrepareReport rep = prepare_cloud(pc, po);
    sc = std::make_unique<ExploreScene>(std::move(pc), rep, ExploreSettings{}, &m);
  }
  return *sc;
}

ExploreScene* trafalgar(const ExploreSettings& s) {
  static std::unique_ptr<ExploreScene> sc;
  const std::string path = std::string(VPBENCH_SHARED_DATA) + "/bal/problem-21-11315-pre.txt";
  if (!sc && std::filesystem::exists(path)) {
    PointCloud pc = read_bal(path);
    PrepareOptions po;
    po.voxel = s.voxel_m / s.metres_per_unit;
    PrepareReport rep = prepare_cloud(pc, po);
    sc = std::make_unique<ExploreScene>(std::move(pc), rep, s);
  }
  return sc.get();
}

void BM_ObserveUpdate(benchmark::State& state) {
  ExploreScene& sc = city();
  Descriptor d(sc.sensed->grid, 45);
  // The explorer's own start pose, turned to where it sees the most points.
  ExploreSettings s;
  s.budget_m = 1;
  Pose h = explore(sc, s, Strategy::Coordinated, 1).robots[0].stops[0].pose;
  std::size_t best = 0;
  for (int k = 0; k < 8; ++k) {
    Pose q = h;
    q.yaw = -3.14159265 + k * 0.785398163;
    auto n = sc.sensed->visible_points(sc.camera, q).size();
    if (n > best) best = n, h = q;
  }
  std::size_t pts = 0;
  for (auto _ : state) {
    auto vis = sc.sensed->visible_points(sc.camera, h);
    auto vox = sc.sensed->visible_voxels(sc.camera, h);
    observe(d, *sc.sensed, h, vis, vox);
    pts = vis.size();
  }
  state.counters["visible_points"] = static_cast<double>(pts);
}
BENCHMARK(BM_ObserveUpdate)->Unit(benchmark::kMicrosecond);

void run(benchmark::State& state, ExploreScene& sc, const ExploreSettings& s) {
  ExploreResult r;
  for (auto _ : state) r = explore(sc, s, Strategy::Coordinated, 1);
  state.counters["observed_fraction"] = r.observed_fraction;
  state.counters["decisions"] = static_cast<double>(r.decisions);
  state.counters["poses_evaluated"] = static_cast<double>(r.poses_evaluated);
  state.counters["observations"] = static_cast<double>(r.observations);
  state.counters["us_per_pose"] =
      benchmark::Counter(static_cast<double>(r.poses_evaluated),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_City400m(benchmark::State& state) {
  ExploreSettings s;
  run(state, city(), s);
}
BENCHMARK(BM_City400m)->Unit(benchmark::kSecond)->Iterations(1);

void BM_Trafalgar400m(benchmark::State& state) {
  ExploreSettings s;
  s.metres_per_unit = 20;
  ExploreScene* sc = trafalgar(s);
  if (!sc) {
    state.SkipWithError("shared data absent: ../shared/data/bal/problem-21-11315-pre.txt (skipped)");
    return;
  }
  run(state, *sc, s);
}
BENCHMARK(BM_Trafalgar400m)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
