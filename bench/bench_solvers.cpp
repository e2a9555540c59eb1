// Solver speed on the ~300-view instances of bench_common.hpp (arg 0: the
// knot, arg 1: the ~50k-face mesh): greedy and lambda-greedy full runs beside
// one pass over the instance's nonzeros (the floor any constructive heuristic
// pays), measured in the same binary; lambda-greedy split into its
// per-instance set-up and its selection loop; the LP relaxation (Ipopt) and
// the exact ILP (CBC, time to proven optimum within 60 s), also on the
// shipped 40-view knot (arg 2), where CBC does prove it. And one question
// of exact's branch and bound at partial cover ("a cover of at most k
// views?") with the multipliers re-optimised at nodes up to a depth or not.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <map>
#include <memory>

#include "bench_common.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "solvers/boundary.hpp"
#include "solvers/partial_bnb.hpp"
#include "solvers/reduce.hpp"
#include "solvers/quantize.hpp"
#include "solvers/solvers.hpp"

namespace {
using namespace vp;

// Arg 2: the shipped 40-view knot (instances/, optima in instances/OPTIMA.tsv),
// small enough for CBC to prove its optimum: the ILP's time to a proof.
const Instance& small_knot() {
  static const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  return inst;
}

const Instance& instance(std::int64_t which) {
  return which == 0 ? bench::knot_instance() : which == 1 ? bench::mesh_instance() : small_knot();
}

double required_for(const Instance& inst, std::int64_t percent) {
  return static_cast<double>(percent) / 100.0 * inst.coverable_weight() * (1 - 1e-9);
}

void label(benchmark::State& state, const Instance& inst) {
  state.SetLabel(inst.name + ", " + std::to_string(inst.num_faces()) + " faces, " + std::to_string(inst.nnz()) +
                 " nonzeros");
}

// One pass over every nonzero, summing the weights of each view's faces with
// view_sum(inst, j): what the passes of the constructive solvers cost.
template <class ViewSum>
void nonzero_pass(benchmark::State& state, ViewSum view_sum) {
  const Instance& inst = instance(state.range(0));
  for (auto _ : state) {
    double s = 0;
    for (std::size_t j = 0; j < inst.num_views(); ++j) s += view_sum(inst, ViewId(static_cast<std::int32_t>(j)));
    benchmark::DoNotOptimize(s);
  }
  label(state, inst);
}

// One add chain.
void BM_NonzeroPass(benchmark::State& state) {
  nonzero_pass(state, [](const Instance& inst, ViewId v) {
    double s = 0;
    for (FaceId f : inst.faces_of(v)) s += inst.face_weight[f.index()];
    return s;
  });
}

// The same pass with four independent sums, as greedy's first pass does it:
// what one pass costs when it is not bound by one add chain.
void BM_NonzeroPassFourSums(benchmark::State& state) {
  nonzero_pass(state, [](const Instance& inst, ViewId v) { return weight_sum(inst.faces_of(v), inst.face_weight); });
}

// The four-sum pass over the instance's 16-bit lists (Instance::visit_faces_of),
// which greedy and lambda-greedy read where the ids fit.
void BM_NonzeroPassShortIds(benchmark::State& state) {
  nonzero_pass(state, [](const Instance& inst, ViewId v) {
    return inst.visit_faces_of(v, [&](auto faces) { return weight_sum(faces, inst.face_weight); });
  });
}

void BM_Greedy(benchmark::State& state) {
  const Instance& inst = instance(state.range(0));
  const double required = required_for(inst, state.range(1));
  std::size_t views = 0;
  for (auto _ : state) {
    CoverState s(inst);
    greedy_order(inst, required, s);
    remove_redundant(s, required);
    views = s.order().size();
  }
  state.counters["views"] = static_cast<double>(views);
  label(state, inst);
}

std::size_t lambda_greedy(BoundaryCover& bc, double required) {
  while (!bc.meets(required)) {
    ViewId v = bc.nbv(1.0);
    if (v.value() < 0) break;
    bc.select(v);
  }
  return bc.order().size();
}

// A full lambda-greedy run (lambda = 1), set-up included.
void BM_LambdaGreedy(benchmark::State& state) {
  const Instance& inst = instance(state.range(0));
  const double required = required_for(inst, state.range(1));
  std::size_t views = 0;
  for (auto _ : state) {
    BoundaryCover bc(inst);
    views = lambda_greedy(bc, required);
  }
  state.counters["views"] = static_cast<double>(views);
  label(state, inst);
}

// The per-instance set-up alone (bitsets, symmetric differences, the empty
// state's gains), which the RL agents pay once per training.
void BM_LambdaGreedySetup(benchmark::State& state) {
  const Instance& inst = instance(state.range(0));
  for (auto _ : state) {
    BoundaryCover bc(inst);
    benchmark::DoNotOptimize(bc.order().data());
  }
  label(state, inst);
}

// The selection loop alone, from a reset state.
void BM_LambdaGreedyLoop(benchmark::State& state) {
  const Instance& inst = instance(state.range(0));
  const double required = required_for(inst, state.range(1));
  BoundaryCover bc(inst);
  std::size_t views = 0;
  for (auto _ : state) {
    bc.reset();
    views = lambda_greedy(bc, required);
  }
  state.counters["views"] = static_cast<double>(views);
  label(state, inst);
}

// Whole solver runs through the framework (reductions, verification), once.
void solver_run(benchmark::State& state, const char* solver) {
  const Instance& inst = instance(state.range(0));
  RunOptions o;
  o.solver = solver;
  o.rcc = static_cast<double>(state.range(1)) / 100.0;
  o.time_limit = 60;
  Solution s;
  for (auto _ : state) s = run_solver(inst, inst.name, o);
  state.counters["views"] = static_cast<double>(s.selected.size());
  state.counters["bound"] = s.lower_bound ? *s.lower_bound : -1;
  state.counters["proven"] = s.status == SolveStatus::Optimal ? 1 : 0;
  state.counters["seconds"] = s.time_s;
  if (s.extra.contains("lp_objective") && s.extra["lp_objective"].is_number())
    state.counters["lp"] = s.extra["lp_objective"].get<double>();
  label(state, inst);
}

// The knot with 100 sphere views at rcc 0.99 (bench/suite: knot-s100),
// reduced as run_solver reduces it, and its LP duals, computed once.
struct PartialQuestion {
  Instance inst;
  Reduction reduction;
  std::vector<double> duals;
};

const PartialQuestion& knot100_partial() {
  static std::unique_ptr<PartialQuestion> q;
  if (q) return *q;
  q = std::make_unique<PartialQuestion>();
  const TriMesh m = make_scene("knot");
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, m.bounds());
  q->inst = extract_instance(m, generate_views("sphere:100", m), c, {});
  q->inst.name = "knot-s100";
  q->reduction = reduce_instance(q->inst, 0.99);
  const Termination lp_term(600);
  q->duals = lp_bound(*q->reduction.reduced, 0.99, lp_term)->multipliers;
  return *q;
}

// Args: k, the subgradient depth (0: the root's duals throughout), the
// steps at each node.
void BM_PartialBnbQuestion(benchmark::State& state) {
  const PartialQuestion& q = knot100_partial();
  const Instance& inst = *q.reduction.reduced;
  const int k = static_cast<int>(state.range(0));
  const Problem p{inst, 0.99, required_weight(inst.coverable_weight(), 0.99)};
  const Termination term(600);
  Progress quiet(term, false);
  const auto excluded = excluded_by_reduced_cost(inst, 0.99, q.duals, k);
  BnbAnswer a;
  for (auto _ : state)
    a = partial_cover_bnb(
        p, k, excluded, q.duals, term, quiet,
        {.subgradient_depth = static_cast<int>(state.range(1)), .subgradient_steps = static_cast<int>(state.range(2))});
  state.counters["nodes"] = static_cast<double>(a.nodes);
  state.counters["cover"] = a.kind == BnbAnswer::Kind::Cover ? 1 : a.kind == BnbAnswer::Kind::None ? 0 : -1;
  state.SetLabel(fmt::format("knot-s100 rcc 0.99, {} rows, at most {} views?", inst.num_faces(), k));
}

void BM_LpIpopt(benchmark::State& state) { solver_run(state, "lp-ipopt"); }
void BM_IlpCbc(benchmark::State& state) { solver_run(state, "ilp-cbc"); }

BENCHMARK(BM_NonzeroPass)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NonzeroPassFourSums)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NonzeroPassShortIds)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Greedy)->ArgsProduct({{0, 1}, {100, 99}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedy)->ArgsProduct({{0, 1}, {100, 99}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedySetup)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LambdaGreedyLoop)->ArgsProduct({{0, 1}, {100, 99}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LpIpopt)->ArgsProduct({{0, 1, 2}, {100, 99}})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_PartialBnbQuestion)
    ->ArgsProduct({{7}, {0, 2, 4}, {30}})
    ->Args({7, 4, 10})
    ->Args({7, 6, 5})
    ->Args({7, 8, 5})
    ->Args({7, 12, 3})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_IlpCbc)->ArgsProduct({{0, 1, 2}, {100, 99}})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
