// Extraction speed: 300 sphere views on the knot and on a ~100k-face mesh (the
// shared bunny when present, else the knot at detail 2), as views/s and rays/s,
// beside a raw Embree occlusion baseline casting the very same rays in the same
// binary (RayScene::occluded on the precomputed ray list), so the ratio shows.
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "mesh/scenes.hpp"
#include "visibility/extract.hpp"

namespace {
using namespace vp;

struct Case {
  TriMesh mesh;
  std::vector<View> views;
  Camera cam;
  std::string label;
};

Case& get_case(int which) {
  static std::unique_ptr<Case> cases[2];
  if (!cases[which]) {
    auto c = std::make_unique<Case>();
    std::string bunny = std::string(VPBENCH_SHARED_DATA) + "/meshes/bunny.obj";
    if (which == 0) {
      c->mesh = make_scene("knot");
      c->label = "knot";
    } else if (std::filesystem::exists(bunny)) {
      c->mesh = load_mesh(bunny);
      c->label = "bunny";
    } else {
      std::fprintf(stderr, "bench: %s absent, using the knot at detail 2 as the ~100k-face mesh\n", bunny.c_str());
      c->mesh = make_scene("knot", {2.0, 1});
      c->label = "knot-detail2";
    }
    c->views = generate_views("sphere:300", c->mesh);
    c->cam.near = -1;
    resolve_camera_limits(c->cam, c->mesh.bounds());
    cases[which] = std::move(c);
  }
  return *cases[which];
}

void BM_Extract(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  RayScene scene(c.mesh);
  ExtractOptions opt;
  opt.cast = state.range(1) ? RayScene::Cast::Packet : RayScene::Cast::Single;
  std::size_t rays = 0;
  for (auto _ : state) {
    auto seen = visible_faces(scene, c.views, c.cam, opt, &rays);
    benchmark::DoNotOptimize(seen);
  }
  state.SetLabel(c.label + " " + std::to_string(c.mesh.num_faces()) + " faces, " +
                 (state.range(1) ? "packets of 16" : "single rays"));
  state.counters["views/s"] =
      benchmark::Counter(static_cast<double>(c.views.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsIterationInvariantRate);
}

// The same occlusion rays extraction casts, precomputed, cast by Embree alone.
void BM_RawEmbreeOcclusion(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  RayScene scene(c.mesh);
  const auto& g = scene.faces();
  std::vector<std::vector<Ray>> per_view(c.views.size());
  std::size_t total = 0;
  for (std::size_t v = 0; v < c.views.size(); ++v) {
    CameraFrame f = camera_frame(c.views[v]);
    double th = std::tan(c.cam.hfov_deg * M_PI / 360), tv = std::tan(c.cam.vfov_deg * M_PI / 360);
    double ci = std::cos(c.cam.incidence_deg * M_PI / 180);
    for (std::size_t k = 0; k < c.mesh.num_faces(); ++k) {
      Vec3 r = g.centroid[k] - c.views[v].position;
      double d = r.norm(), z = r.dot(f.forward);
      if (!(d > c.cam.near && d < c.cam.far) || z <= 0 || std::abs(r.dot(f.right)) > z * th ||
          std::abs(r.dot(f.up)) > z * tv || !(-g.normal[k].dot(r) > ci * d))
        continue;
      per_view[v].push_back(Ray{c.views[v].position, r / d, d - scene.epsilon()});
    }
    total += per_view[v].size();
  }
  std::vector<std::vector<std::uint8_t>> blocked(c.views.size());
  for (auto _ : state) {
    // Parallel over views like extraction, so both use the same cores.
    tbb::parallel_for(std::size_t(0), c.views.size(), [&](std::size_t v) {
      scene.occluded(per_view[v], blocked[v], state.range(1) ? RayScene::Cast::Packet : RayScene::Cast::Single);
    });
    benchmark::DoNotOptimize(blocked);
  }
  state.SetLabel(c.label + " same rays, Embree only");
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(total), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_Extract)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawEmbreeOcclusion)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
