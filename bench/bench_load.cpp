// Loading speed: a binary instance (.vpb) parsed from memory, finalize alone
// (the transposes and, beside them, the fingerprint), and the fingerprint's
// hash over the face ids alone, on the knot at detail 2 with sphere:1000
// views (102 400 faces, 21.4 M nonzeros: lists far larger than the caches),
// extracted once. Whole files up to 257 M nonzeros: bench/scaling.sh.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "core/io.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "visibility/extract.hpp"

namespace {
using namespace vp;

const Instance& large_knot() {
  static std::unique_ptr<Instance> inst;
  if (!inst) {
    const TriMesh mesh = make_scene("knot", {2.0, 1});
    Camera cam;
    cam.near = -1;
    resolve_camera_limits(cam, mesh.bounds());
    inst = std::make_unique<Instance>(extract_instance(mesh, generate_views("sphere:1000", mesh), cam, {}));
  }
  return *inst;
}

void set_counters(benchmark::State& state, const Instance& inst) {
  state.counters["nonzeros/s"] =
      benchmark::Counter(static_cast<double>(inst.nnz()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ParseVpb(benchmark::State& state) {
  const std::string bytes = vpb_bytes(large_knot());
  for (auto _ : state) benchmark::DoNotOptimize(parse_vpb(bytes, "memory").nnz());
  set_counters(state, large_knot());
}

void BM_Finalize(benchmark::State& state) {
  Instance inst = large_knot();
  for (auto _ : state) inst.finalize("copy");
  set_counters(state, inst);
}

void BM_FingerprintIds(benchmark::State& state) {
  const Instance& inst = large_knot();
  for (auto _ : state) {
    Fnv1a h;
    for (FaceId f : inst.set_faces) h.u64(static_cast<std::uint64_t>(f.value()));
    benchmark::DoNotOptimize(h.digest());
  }
  set_counters(state, inst);
}

BENCHMARK(BM_ParseVpb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Finalize)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FingerprintIds)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
