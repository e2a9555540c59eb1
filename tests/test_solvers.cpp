#include <fcntl.h>
#include <signal.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <thread>
#include <sstream>

#include <tbb/task_arena.h>

#include "core/error.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "solution/verify.hpp"
#include "solvers/boundary.hpp"
#include "solvers/child.hpp"
#include "solvers/coverage.hpp"
#include "solvers/quantize.hpp"
#include "solvers/reduce.hpp"
#include "solvers/solvers.hpp"
#include "random_instances.hpp"
#include "small_knot.hpp"
#include "test_util.hpp"
#include "visibility/extract.hpp"

namespace vp {
namespace {

// Anytime solvers stop at the iteration limit, so results do not depend on
// the machine's speed.
// OR-Library files with proven optima (../shared/data/orlib/OPTIMA.tsv).
const std::pair<const char*, double> kOrlibOptima[] = {{"scp41", 429}, {"scp42", 512}, {"scp43", 516},
                                                       {"scp44", 494}, {"scp45", 512}, {"scp51", 253}};

Solution run(const Instance& inst, const std::string& solver, double rcc, double time_limit = 10,
             std::vector<std::string> params = {}, std::uint64_t seed = 1, std::int64_t iterations = 20000) {
  RunOptions o;
  o.solver = solver;
  o.rcc = rcc;
  o.time_limit = time_limit;
  o.iteration_limit = iterations;
  o.params = std::move(params);
  o.seed = seed;
  return run_solver(inst, "test", o);
}

TEST(Solvers, AgainstBruteForceOnRandomSmallInstances) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    bool unit = trial % 2 == 0;
    Instance inst = random_instance(rng, 8 + trial % 9, 25, unit);
    for (double rcc : {1.0, 0.8}) {
      double opt = brute_force(inst, rcc);
      for (const auto& e : solver_registry()) {
        Solution s = run(inst, e.info.name, rcc, 10, {}, 1, 2000);
        Verdict v = verify(inst, s);
        ASSERT_TRUE(v.ok) << e.info.name << " trial " << trial << ": " << (v.problems.empty() ? "" : v.problems[0])
                          << " " << s.extra.value("error", "")
                          << s.extra.value("verification", nlohmann::json::array()).dump() << " rcc " << rcc
                          << " extra " << s.extra.dump().substr(0, 400);
        EXPECT_GE(s.objective, opt - 1e-9) << e.info.name;
        if (s.lower_bound) EXPECT_LE(*s.lower_bound, opt + 1e-9) << e.info.name;
        if (e.info.caps.proves_optimality) {
          EXPECT_EQ(s.status, SolveStatus::Optimal) << e.info.name;
          EXPECT_NEAR(s.objective, opt, 1e-9) << e.info.name << " trial " << trial << " rcc " << rcc;
        }
      }
    }
  }
}

// Multipliers far from dual feasible (Ipopt at its loosest tolerance, like
// an LP stopped early under load), lifted from the reduced instance's
// components to the original: every answer verifies, and its bound holds.
TEST(LpIpopt, BoundsFromLooseMultipliersStayVerifiable) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const Instance inst = random_instance(rng, 8 + trial % 9, 25, trial % 2 == 0);
    const double opt = brute_force(inst, 1.0);
    const Solution s = run(inst, "lp-ipopt", 1.0, 10, {"tol=0.01"}, 1, 2000);
    const Verdict v = verify(inst, s);
    ASSERT_TRUE(v.ok) << "trial " << trial << ": " << (v.problems.empty() ? "" : v.problems[0]);
    ASSERT_TRUE(s.lower_bound);
    EXPECT_LE(*s.lower_bound, opt + 1e-9);
  }
}

// A bound above what its multipliers certify, with no search proof, is
// lowered to the certified value and the claim kept; an optimality that the
// lowered bound no longer shows becomes feasible; a search proof keeps it.
TEST(Framework, AnUncertifiedBoundIsLoweredToItsCertificate) {
  std::mt19937 rng(3);
  const Instance inst = random_instance(rng, 10, 30, true);
  const std::vector<double> u(inst.num_faces(), 0.05);
  const double proved = certified_bound(inst, 1.0, u);
  Solution sol;
  sol.rcc = 1.0;
  sol.objective = 4;
  sol.lower_bound = 4;
  sol.status = SolveStatus::Optimal;
  const Termination term(60);
  Solution searched = sol;
  searched.bound_proof = "branch and bound";
  keep_bound_verifiable(inst, u, term, sol);
  ASSERT_LT(proved, 4);
  EXPECT_DOUBLE_EQ(*sol.lower_bound, proved);
  EXPECT_DOUBLE_EQ(sol.extra["bound_not_certified"].get<double>(), 4);
  EXPECT_EQ(sol.status, SolveStatus::Feasible);
  keep_bound_verifiable(inst, u, term, searched);
  EXPECT_DOUBLE_EQ(*searched.lower_bound, 4);
  EXPECT_EQ(searched.status, SolveStatus::Optimal);
}

// Components of the reduced instance that hold one view are their own
// optimum: every solver that reduces reports the cube12 instance (seven such
// components at full cover) optimal, with a certificate proving it.
TEST(Framework, OneViewComponentsAreProvenWithoutTheSolver) {
  const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/cube-sphere12.vpi");
  for (const char* solver : {"local-search", "annealing", "lp-ipopt", "ilp-cbc"}) {
    const Solution s = run(inst, solver, 1.0, 10, {}, 1, 2000);
    EXPECT_EQ(s.status, SolveStatus::Optimal) << solver;
    EXPECT_EQ(s.extra.value("components", 0), 7) << solver;
    const Verdict v = verify(inst, s);
    ASSERT_TRUE(v.ok) << solver;
    ASSERT_TRUE(v.certified_bound) << solver;
    EXPECT_DOUBLE_EQ(*v.certified_bound, s.objective) << solver;
  }
}

TEST(LambdaGreedy, IncrementalBoundaryEqualsRecomputationAfterEveryStep) {
  Instance inst = test::small_knot("sphere:60");
  std::mt19937 rng(3);
  for (int seq = 0; seq < 4; ++seq) {
    BoundaryCover bc(inst);
    for (int step = 0; step < 12; ++step) {
      ViewId v(static_cast<std::int32_t>(rng() % inst.num_views()));
      double predicted = bc.boundary() + bc.delta_boundary(v);
      bc.select(v);
      EXPECT_NEAR(bc.boundary(), bc.boundary_from_scratch(), 1e-9 * (1 + bc.boundary()));
      EXPECT_NEAR(bc.boundary(), predicted, 1e-9 * (1 + bc.boundary()));
      // The maintained gains of every view equal a from-scratch evaluation.
      for (std::size_t j = 0; j < inst.num_views(); j += 7) {
        ViewId w(static_cast<std::int32_t>(j));
        if (bc.selected(w)) continue;
        EXPECT_NEAR(bc.delta_boundary(w), bc.delta_boundary_from_scratch(w), 1e-9 * (1 + bc.boundary()));
      }
    }
  }
}

// The per-instance set-up runs on the cores in pieces fixed by the instance,
// and so do the edge transitions of large selections: the same gains, bit for
// bit, on one thread and on two, and equal to the definition after every
// selection (100 views: two words of view bits; 38 400 edges: many pieces;
// the first random selections change thousands of edges).
TEST(LambdaGreedy, SetUpIsTheSameOnOneAndTwoThreads) {
  const TriMesh knot = make_scene("knot");
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, knot.bounds());
  const Instance inst = extract_instance(knot, generate_views("sphere:100", knot), c, {});
  ASSERT_GT(inst.num_views(), 64u);
  ASSERT_GT(inst.num_edges(), 4096u);
  auto built = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] { return std::make_unique<BoundaryCover>(inst); });
  };
  auto one = built(1), two = built(2);
  std::mt19937 rng(5);
  for (int step = 0; step < 6; ++step) {
    for (std::size_t j = 0; j < inst.num_views(); ++j) {
      ViewId w(static_cast<std::int32_t>(j));
      if (one->selected(w)) continue;
      ASSERT_EQ(one->delta_boundary(w), two->delta_boundary(w)) << "view " << j << " step " << step;
      ASSERT_EQ(one->delta_area(w), two->delta_area(w)) << "view " << j << " step " << step;
      if (j % 9 == 0)
        EXPECT_NEAR(two->delta_boundary(w), two->delta_boundary_from_scratch(w), 1e-9 * (1 + two->boundary()))
            << "view " << j << " step " << step;
    }
    ASSERT_EQ(one->nbv(1.0), two->nbv(1.0));
    const ViewId v(static_cast<std::int32_t>(rng() % inst.num_views()));
    tbb::task_arena(1).execute([&] { one->select(v); });
    tbb::task_arena(2).execute([&] { two->select(v); });
    ASSERT_EQ(one->boundary(), two->boundary());
    EXPECT_NEAR(two->boundary(), two->boundary_from_scratch(), 1e-9 * (1 + two->boundary())) << "step " << step;
  }
}

// Greedy's passes run on the cores on large instances (the 100-view knot has
// 5 x 10^5 nonzeros, above the threshold): the same order on one thread and on
// two, from nothing and from a partial cover, and that order is the
// definition's: the view with the most uncovered quantized weight per unit
// cost, ties to the lowest id, until the target is met.
TEST(Greedy, SameOnOneAndTwoThreadsAndEqualsTheDefinition) {
  const TriMesh knot = make_scene("knot");
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, knot.bounds());
  Instance inst = extract_instance(knot, generate_views("sphere:100", knot), c, {});
  ASSERT_GT(inst.nnz(), std::size_t{1} << 18);
  for (std::size_t j = 0; j < inst.num_views(); ++j) inst.view_cost[j] = 1.0 + static_cast<double>(j % 3);
  const QuantizedWeights q(inst);
  for (double rcc : {1.0, 0.95}) {
    const double required = rcc * inst.coverable_weight() * (1 - kCoverageTolerance);
    for (std::vector<std::int32_t> start : {std::vector<std::int32_t>{}, std::vector<std::int32_t>{7, 40}}) {
      auto greedy = [&](int threads) {
        tbb::task_arena arena(threads);
        return arena.execute([&] {
          CoverState s(inst);
          for (auto v : start) s.select(ViewId(v));
          greedy_order(inst, required, s);
          return s;
        });
      };
      const CoverState s1 = greedy(1), s2 = greedy(2);
      const auto& one = s1.order();
      ASSERT_EQ(one, s2.order()) << "rcc " << rcc << ", " << start.size() << " views to start from";
      // Greedy counts its faces while it covers them (CoverState::adopt): the
      // state it leaves is the one its picks give when selected one by one.
      for (const CoverState* s : {&s1, &s2}) {
        CoverState by_select(inst);
        for (ViewId v : one) by_select.select(v);
        EXPECT_EQ(s->counts(), by_select.counts());
        EXPECT_EQ(s->cost(), by_select.cost());
        EXPECT_NEAR(s->covered(), by_select.covered(), 1e-12 * inst.coverable_weight());
        EXPECT_TRUE(s->check().empty()) << s->check().front();
        for (std::size_t j = 0; j < inst.num_views(); ++j)
          EXPECT_EQ(s->selected(ViewId(static_cast<std::int32_t>(j))),
                    by_select.selected(ViewId(static_cast<std::int32_t>(j))));
        for (std::size_t k = 0; k < std::min<std::size_t>(3, one.size()); ++k) by_select.deselect(one[k]);
        EXPECT_TRUE(by_select.check().empty()) << by_select.check().front();
      }
      std::vector<char> covered(inst.num_faces(), 0);
      std::vector<ViewId> expected;
      for (auto v : start) {
        expected.push_back(ViewId(v));
        for (FaceId f : inst.faces_of(ViewId(v))) covered[f.index()] = 1;
      }
      auto quantized_covered = [&] {
        double a = 0;
        for (std::size_t i = 0; i < covered.size(); ++i) a += covered[i] ? q.weight[i] : 0.0;
        return a;
      };
      while (quantized_covered() < q.required(required, inst.num_faces())) {
        double best = 0;
        std::size_t pick = inst.num_views();
        for (std::size_t j = 0; j < inst.num_views(); ++j) {
          double g = 0;
          for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j))))
            g += covered[f.index()] ? 0.0 : q.weight[f.index()];
          if (g / inst.view_cost[j] > best) {
            best = g / inst.view_cost[j];
            pick = j;
          }
        }
        ASSERT_LT(pick, inst.num_views());
        expected.push_back(ViewId(static_cast<std::int32_t>(pick)));
        for (FaceId f : inst.faces_of(expected.back())) covered[f.index()] = 1;
      }
      EXPECT_EQ(one, expected) << "rcc " << rcc << ", " << start.size() << " views to start from";
    }
  }
}

// Random adjacency: edges with 1 to 4 faces (mesh-boundary, interior and
// non-manifold). 70 views over 150 faces: dense enough for BoundaryCover's
// bitsets, which then span word borders; 400 views over 150 faces: sparse
// sets, kept as lists.
Instance random_adjacent_instance(std::mt19937& rng, int views = 70) {
  Instance inst = random_instance(rng, views, 150, true);
  Instance out;
  out.view_cost = inst.view_cost;
  out.face_weight = inst.face_weight;
  out.set_offsets = inst.set_offsets;
  out.set_faces = inst.set_faces;
  for (int e = 0; e < 260; ++e) {
    const int d = e % 10 == 0 ? 3 + static_cast<int>(rng() % 2) : e % 7 == 0 ? 1 : 2;
    std::vector<FaceId> fs;
    while (static_cast<int>(fs.size()) < d) {
      FaceId f(static_cast<std::int32_t>(rng() % 150));
      if (std::find(fs.begin(), fs.end(), f) == fs.end()) fs.push_back(f);
    }
    std::sort(fs.begin(), fs.end());
    out.edge_length.push_back(0.25 + static_cast<double>(rng() % 8));
    out.edge_faces.insert(out.edge_faces.end(), fs.begin(), fs.end());
    out.edge_offsets.push_back(static_cast<std::int64_t>(out.edge_faces.size()));
  }
  out.finalize("random-adjacent");
  return out;
}

TEST(LambdaGreedy, MaintainedGainsEqualTheDefinitionOnRandomAdjacency) {
  // After every selection the maintained boundary and every view's boundary
  // gain equal the definition evaluated edge by edge, and a cover rebuilt by
  // lazy replay (the RL environment's path) holds bit-identical gains.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 8; ++trial) {
    Instance inst = random_adjacent_instance(rng, trial < 6 ? 70 : 400);
    BoundaryCover bc(inst), lazy(inst);
    for (int step = 0; step < 20; ++step) {
      ViewId v(static_cast<std::int32_t>(rng() % inst.num_views()));
      bc.select(v);
      lazy.reset();
      for (ViewId u : bc.order()) lazy.select_lazy(u);
      // A lazy replay leaves the boundary to be recomputed, and says so.
      ASSERT_EQ(lazy.level(), BoundaryCover::Level::Covered);
      EXPECT_THROW(lazy.boundary(), std::logic_error);
      EXPECT_TRUE(lazy.check(BoundaryCover::Level::Covered).empty());
      lazy.recompute(BoundaryCover::Level::Boundary);
      ASSERT_EQ(lazy.level(), BoundaryCover::Level::Boundary);
      ASSERT_TRUE(bc.check(BoundaryCover::Level::Exact).empty()) << bc.check(BoundaryCover::Level::Exact).front();
      ASSERT_EQ(bc.boundary(), bc.boundary_from_scratch()) << "trial " << trial << " step " << step;
      ASSERT_EQ(bc.boundary(), lazy.boundary());
      for (std::size_t j = 0; j < inst.num_views(); ++j) {
        ViewId w(static_cast<std::int32_t>(j));
        if (bc.selected(w)) continue;
        ASSERT_EQ(bc.delta_boundary(w), bc.delta_boundary_from_scratch(w)) << "view " << j << " step " << step;
        ASSERT_EQ(bc.delta_boundary(w), lazy.delta_boundary(w));
        ASSERT_EQ(bc.delta_area(w), lazy.delta_area(w));
      }
      for (double lambda : {0.0, 1.0, 2.0}) ASSERT_EQ(bc.nbv(lambda), lazy.nbv(lambda));
      lazy.recompute(BoundaryCover::Level::Exact);
      ASSERT_EQ(lazy.level(), BoundaryCover::Level::Exact);
      ASSERT_TRUE(lazy.check(BoundaryCover::Level::Exact).empty()) << lazy.check(BoundaryCover::Level::Exact).front();
    }
  }
}

// An instance's 16-bit id lists (Instance::visit_faces_of / visit_views_of)
// are used only where every id fits. Padding an instance past 65 536 faces
// (uncoverable ones) or 65 536 views (empty ones) switches greedy and
// lambda-greedy to the 32-bit lists, and the padded faces lambda-greedy from
// bitsets to face lists: the picks must not change.
TEST(Greedy, ShortAndLongIdListsGiveTheSamePicks) {
  std::mt19937 rng(5);
  const Instance base = random_adjacent_instance(rng, 40);
  constexpr std::int32_t kPad = 1 << 16;
  Instance wide_faces = base, wide_views = base;
  wide_faces.face_weight.resize(base.num_faces() + kPad, 0.5);
  wide_faces.finalize("padded faces");
  wide_views.view_cost.resize(base.num_views() + kPad, 1.0);
  wide_views.set_offsets.resize(base.num_views() + kPad + 1, wide_views.set_offsets.back());
  wide_views.finalize("padded views");
  auto width = [](const Instance& inst) {
    return std::pair{inst.visit_faces_of(ViewId(0), [](auto ids) { return sizeof(ids[0]); }),
                     inst.visit_views_of(FaceId(0), [](auto ids) { return sizeof(ids[0]); })};
  };
  ASSERT_EQ(width(base), std::pair(std::size_t{2}, std::size_t{2}));
  ASSERT_EQ(width(wide_faces), std::pair(std::size_t{4}, std::size_t{2}));
  ASSERT_EQ(width(wide_views), std::pair(std::size_t{2}, std::size_t{4}));
  auto greedy = [](const Instance& inst) {
    CoverState s(inst);
    greedy_order(inst, inst.coverable_weight(), s);
    remove_redundant(s, inst.coverable_weight());
    return std::pair{s.order(), s.covered()};
  };
  auto lambda_one = [](const Instance& inst) {
    BoundaryCover bc(inst);
    std::vector<std::pair<ViewId, double>> picks;
    while (!bc.meets(inst.coverable_weight())) {
      const ViewId v = bc.nbv(1.0);
      if (v.value() < 0) break;
      bc.select(v);
      picks.emplace_back(v, bc.boundary());
    }
    return picks;
  };
  const auto g = greedy(base);
  ASSERT_FALSE(g.first.empty());
  EXPECT_EQ(greedy(wide_faces), g);
  EXPECT_EQ(greedy(wide_views), g);
  const auto l = lambda_one(base);
  ASSERT_FALSE(l.empty());
  EXPECT_EQ(lambda_one(wide_faces), l);
  EXPECT_EQ(lambda_one(wide_views), l);
}

TEST(LambdaGreedy, LambdaZeroEqualsGreedy) {
  Instance inst = test::small_knot("sphere:60");
  for (double rcc : {1.0, 0.99, 0.9}) {
    Solution g = run(inst, "greedy", rcc), l = run(inst, "lambda-greedy", rcc, 10, {"lambda=0"});
    EXPECT_EQ(g.selected, l.selected) << "rcc " << rcc;
  }
}

// nbv0=paper: Alg. 1 as written, NBV(0) only among the views that see a
// covered face, falling back to all views when none of those adds area.
TEST(LambdaGreedy, NbvZeroAsPublishedPicksOnlyOverlappingViews) {
  Instance inst = test::small_knot("sphere:60");
  Solution g = run(inst, "lambda-greedy", 1.0, 10, {"lambda=0", "prune=false", "nbv0=paper"});
  ASSERT_TRUE(verify(inst, g).ok);
  std::vector<char> covered(inst.num_faces(), 0), chosen(inst.num_views(), 0);
  auto sees_covered = [&](ViewId v) {
    for (FaceId f : inst.faces_of(v))
      if (covered[f.index()]) return true;
    return false;
  };
  auto adds_area = [&](ViewId v) {
    for (FaceId f : inst.faces_of(v))
      if (!covered[f.index()]) return true;
    return false;
  };
  int fallbacks = 0;
  for (std::size_t k = 0; k < g.selected.size(); ++k) {
    const ViewId v = g.selected[k];
    if (k > 0 && !sees_covered(v)) {
      ++fallbacks;
      for (std::size_t j = 0; j < inst.num_views(); ++j) {
        const ViewId u(static_cast<std::int32_t>(j));
        EXPECT_FALSE(!chosen[j] && sees_covered(u) && adds_area(u)) << "step " << k << ": view " << j;
      }
    }
    chosen[v.index()] = 1;
    for (FaceId f : inst.faces_of(v)) covered[f.index()] = 1;
  }
  EXPECT_EQ(fallbacks, 0);
  // The default stays Chvatal's greedy; a value other than greedy or paper is refused.
  EXPECT_EQ(run(inst, "lambda-greedy", 1.0, 10, {"lambda=0", "nbv0=greedy"}).selected,
            run(inst, "greedy", 1.0).selected);
  EXPECT_THROW(run(inst, "lambda-greedy", 1.0, 10, {"nbv0=published"}), InputError);
}

TEST(LambdaGreedy, LambdaOnePicksTheCompactView) {
  // A strip of 4 unit squares (8 triangles) in a row. After the first view
  // covers square 0, two candidates add the same area: one covers squares
  // 1 and 3 (two pieces, long boundary), the other squares 1 and 2 (compact).
  TriMesh strip;
  for (int k = 0; k <= 4; ++k) {
    strip.vertices.push_back(Vec3(k, 0, 0));
    strip.vertices.push_back(Vec3(k, 1, 0));
  }
  for (int k = 0; k < 4; ++k) {
    int a = 2 * k, b = 2 * k + 1, c = 2 * k + 2, d = 2 * k + 3;
    strip.triangles.push_back({a, c, d});
    strip.triangles.push_back({a, d, b});
  }
  MeshEdges e = build_edges(strip);
  Instance inst;
  auto sq = [](std::initializer_list<int> s) {
    std::vector<FaceId> f;
    for (int q : s) {
      f.push_back(FaceId(2 * q));
      f.push_back(FaceId(2 * q + 1));
    }
    return f;
  };
  std::vector<std::vector<FaceId>> sets = {sq({0}), sq({1, 3}), sq({1, 2}), sq({3})};
  for (auto& s : sets) {
    inst.view_cost.push_back(1);
    inst.set_faces.insert(inst.set_faces.end(), s.begin(), s.end());
    inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
  }
  inst.face_weight.assign(8, 0.5);
  inst.edge_length = e.length;
  inst.edge_offsets = e.offsets;
  inst.edge_faces = e.faces;
  inst.finalize("strip");
  BoundaryCover bc(inst);
  bc.select(ViewId(0));
  EXPECT_EQ(bc.nbv(1.0), ViewId(2)) << "lambda = 1 prefers the shorter boundary";
  EXPECT_EQ(bc.nbv(0.0), ViewId(1)) << "lambda = 0 is greedy: equal area, lowest id";
  EXPECT_NEAR(bc.boundary(), 4.0, 1e-8);  // lengths are quantized to 2^-30 of the longest
}

TEST(Solvers, OrlibKnownOptimaProvedByCbc) {
  for (auto [name, opt] : kOrlibOptima) {
    std::string path = test::shared_data() + "/orlib/" + name + ".txt";
    VP_REQUIRE_SHARED(path);
    Instance inst = read_instance(path);
    Solution s = run(inst, "ilp-cbc", 1.0, 120 * test::time_scale());
    EXPECT_EQ(s.status, SolveStatus::Optimal) << name;
    EXPECT_DOUBLE_EQ(s.objective, opt) << name;
    EXPECT_TRUE(verify(inst, s).ok) << name;
  }
}

TEST(Solvers, ShippedInstancesKeepTheirProvenOptima) {
  // instances/cube-sphere12.vpi: the cube scene with 12 sphere views, optimum
  // proven by ilp-cbc and recorded in instances/OPTIMA.tsv.
  std::string dir = std::string(VPBENCH_SOURCE_DIR) + "/instances";
  std::ifstream tsv(dir + "/OPTIMA.tsv");
  ASSERT_TRUE(tsv.good()) << "instances/OPTIMA.tsv missing";
  std::string line;
  std::getline(tsv, line);
  int rows = 0;
  while (std::getline(tsv, line)) {
    std::istringstream in(line);
    std::string file;
    double rcc, opt;
    in >> file >> rcc >> opt;
    Instance inst = read_instance(dir + "/" + file);
    Solution s = run(inst, "ilp-cbc", rcc, 60 * test::time_scale());
    EXPECT_EQ(s.status, SolveStatus::Optimal) << file;
    EXPECT_DOUBLE_EQ(s.objective, opt) << file << " rcc " << rcc;
    Solution g = run(inst, "greedy", rcc);
    EXPECT_GE(g.objective, opt) << file;
    ++rows;
  }
  EXPECT_GT(rows, 0);
}

// lp-ipopt generates its coverage rows (fewest views first, then the rows the
// LP violates): from 40 first rows it must reach the LP over all rows, at full
// and partial cover, and every round's bound must stay below the optimum.
TEST(LpIpopt, RowGenerationReachesTheFullLp) {
  const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  for (auto [rcc, opt] : {std::pair{1.0, 12.0}, std::pair{0.99, 9.0}}) {
    const Solution full = run(inst, "lp-ipopt", rcc, 60 * test::time_scale(), {"rows=0"});
    const Solution gen = run(inst, "lp-ipopt", rcc, 60 * test::time_scale(), {"rows=40"});
    ASSERT_EQ(full.extra["lp_rounds"].size(), 1u) << rcc;
    ASSERT_GT(gen.extra["lp_rounds"].size(), 1u) << rcc;
    EXPECT_EQ(gen.extra["lp_rounds"][0]["rows"], 40) << rcc;
    ASSERT_TRUE(full.extra["lp_objective"].is_number() && gen.extra["lp_objective"].is_number()) << rcc;
    const double a = full.extra["lp_objective"], b = gen.extra["lp_objective"];
    EXPECT_NEAR(a, b, 1e-5 * a) << rcc;
    EXPECT_LT(gen.extra["lp_rounds"].back()["rows"].get<double>(), static_cast<double>(inst.num_faces())) << rcc;
    for (const Solution* s : {&full, &gen}) {
      ASSERT_TRUE(s->lower_bound) << rcc;
      EXPECT_LE(*s->lower_bound, opt) << rcc;
      EXPECT_TRUE(verify(inst, *s).ok) << rcc;
    }
    EXPECT_EQ(*full.lower_bound, *gen.lower_bound) << rcc;
  }
  // Random small instances: a bound from two first rows never exceeds the
  // brute-force optimum.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    const Instance small = random_instance(rng, 10, 25, trial % 2 == 0);
    for (double rcc : {1.0, 0.8}) {
      const Solution s = run(small, "lp-ipopt", rcc, 10, {"rows=2"});
      ASSERT_TRUE(verify(small, s).ok) << trial;
      if (s.lower_bound) EXPECT_LE(*s.lower_bound, brute_force(small, rcc) + 1e-9) << trial << " rcc " << rcc;
    }
  }
}

// A child (solvers/child.hpp) whose library code flushes stdout must not write
// the parent's unwritten output a second time.
TEST(Child, ParentOutputIsNotRepeatedByTheChild) {
  const auto dir = test::temp_dir();
  const std::string path = (dir / "stdout.txt").string();
  std::fflush(stdout);
  const int saved = ::dup(1);
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(saved, 0);
  ASSERT_GE(file, 0);
  ::dup2(file, 1);
  std::printf("parent, not yet flushed;");
  const Termination term(10);
  const ChildResult r = run_in_child(term, 10, [](const std::function<void(const std::string&)>& send) {
    std::printf("child;");
    std::fflush(stdout);
    send("done");
  });
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  ::close(file);
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(r.output, "done");
  std::ifstream in(path);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, "parent, not yet flushed;child;");
}

// A library's child process that dies by itself (here by SIGKILL, which
// sanitizers cannot intercept, on its first run, marked by a file) is run once more and its death reported; one
// that dies every time is reported unfinished with the signal; a child ended
// at the deadline is not run again, nor one that computes past the stall
// time without sleeping.
TEST(Child, AChildThatDiesIsRunOnceMoreAndItsDeathReported) {
  const std::string mark = (test::temp_dir() / "died-once").string();
  std::remove(mark.c_str());
  const Termination term(30);
  const ChildResult once = run_in_child(term, 30, [&](const std::function<void(const std::string&)>& send) {
    send("partial ");
    if (!std::ifstream(mark)) {
      std::ofstream(mark) << "x";
      ::kill(::getpid(), SIGKILL);
    }
    send("done");
  });
  EXPECT_TRUE(once.finished);
  EXPECT_EQ(once.output, "partial done");
  EXPECT_EQ(once.retried_after.rfind("signal 9", 0), 0u) << once.retried_after;
  const ChildResult always =
      run_in_child(term, 30, [](const std::function<void(const std::string&)>&) { ::kill(::getpid(), SIGKILL); });
  EXPECT_FALSE(always.finished);
  EXPECT_FALSE(always.ended_by_parent);
  EXPECT_EQ(always.how.rfind("signal 9", 0), 0u) << always.how;
  EXPECT_EQ(always.retried_after.rfind("signal 9", 0), 0u) << always.retried_after;
  const ChildResult thrown = run_in_child(
      term, 30, [](const std::function<void(const std::string&)>&) { throw std::runtime_error("library failure"); });
  EXPECT_EQ(thrown.how, "exit 1");
  // Asleep without CPU time (a deadlock after the fork): ended after
  // stall_s and run once more.
  const ChildResult stuck = run_in_child(
      term, 30,
      [](const std::function<void(const std::string&)>& send) {
        send("waiting");
        for (;;) ::pause();
      },
      nullptr, {}, 1.0);
  EXPECT_FALSE(stuck.finished);
  EXPECT_FALSE(stuck.ended_by_parent);
  EXPECT_EQ(stuck.how.rfind("stalled", 0), 0u) << stuck.how;
  EXPECT_EQ(stuck.retried_after.rfind("stalled", 0), 0u) << stuck.retried_after;
  EXPECT_LT(term.elapsed(), 10 * test::time_scale());
  const Termination short_term(0.3);
  const ChildResult slow = run_in_child(short_term, 0.3, [](const std::function<void(const std::string&)>& send) {
    send("started");
    for (;;) ::pause();
  });
  EXPECT_FALSE(slow.finished);
  EXPECT_TRUE(slow.ended_by_parent);
  EXPECT_EQ(slow.output, "started");
  EXPECT_EQ(slow.how, "ended at the deadline");
  EXPECT_EQ(slow.retried_after, "");
  const ChildResult busy = run_in_child(
      term, 30,
      [](const std::function<void(const std::string&)>& send) {
        const auto t0 = std::chrono::steady_clock::now();
        volatile double x = 0;
        while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(2500)) x = x + 1;
        send("computed");
      },
      nullptr, {}, 1.0);
  EXPECT_TRUE(busy.finished) << busy.how;
  EXPECT_EQ(busy.output, "computed");
  EXPECT_EQ(busy.retried_after, "");
}

// CoverState::removable stops reading a view's faces once part of its loss is
// too much; its answer must still be the full predicate's, also at the
// boundary (required exactly covered - loss, and one ulp either side). Views
// of ~1 000 faces, so that the early exit can be taken.
TEST(CoverState, RemovableEqualsTheFullLossPredicate) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const Instance inst = random_instance(rng, 6, 3000, trial % 2 == 0);
    CoverState s(inst);
    for (std::size_t j = 0; j < inst.num_views(); j += 1 + trial % 2) s.select(ViewId(static_cast<std::int32_t>(j)));
    int refused = 0;
    for (ViewId v : s.order()) {
      ASSERT_GT(inst.faces_of(v).size(), 512u);
      const double edge = s.covered() - s.loss(v);
      for (double r :
           {edge, std::nextafter(edge, 0.0), std::nextafter(edge, 1e300), 0.0, s.covered(), edge + 1.0, edge - 1.0}) {
        EXPECT_EQ(s.removable(v, r), s.covered() - s.loss(v) >= r) << "view " << v.value() << " required " << r;
        refused += s.covered() - s.loss(v) < r;
      }
    }
    EXPECT_GT(refused, 0);
  }
}

TEST(Solvers, SharedImprovementPassNeverHurts) {
  Instance inst = test::small_knot("sphere:60");
  for (const char* name : {"greedy", "alternating-lambda", "annealing"}) {
    RunOptions o;
    o.solver = name;
    o.iteration_limit = 2000;
    Solution plain = run_solver(inst, "knot", o);
    o.improve = true;
    Solution better = run_solver(inst, "knot", o);
    EXPECT_TRUE(verify(inst, better).ok) << name;
    EXPECT_LE(better.objective, plain.objective) << name;
  }
}

// The exact reductions against their definitions on random instances with
// repeated rows: one reduced row per distinct view set (weights added, none
// lost); at rcc = 1 the optimum is unchanged by dropping dominated rows and
// columns; every reduced view maps to an original view whose rows it keeps.
TEST(Solvers, ReductionsKeepTheProblem) {
  std::mt19937 rng(33);
  for (int trial = 0; trial < 8; ++trial) {
    Instance base = random_instance(rng, 10, 18, trial % 2 == 0);
    Instance inst;  // every face twice, the copy with another weight
    inst.view_cost = base.view_cost;
    inst.face_weight = base.face_weight;
    for (double w : base.face_weight) inst.face_weight.push_back(w + 1);
    for (std::size_t j = 0; j < base.num_views(); ++j) {
      auto fs = base.faces_of(ViewId(static_cast<std::int32_t>(j)));
      for (FaceId f : fs) inst.set_faces.push_back(f);
      for (FaceId f : fs) inst.set_faces.push_back(FaceId(f.value() + 18));
      inst.set_offsets.push_back(static_cast<std::int64_t>(inst.set_faces.size()));
    }
    inst.finalize("doubled");
    std::set<std::vector<std::int32_t>> distinct;
    for (std::size_t i = 0; i < inst.num_faces(); ++i) {
      std::vector<std::int32_t> vs;
      for (ViewId v : inst.views_of(FaceId(static_cast<std::int32_t>(i)))) vs.push_back(v.value());
      if (!vs.empty()) distinct.insert(vs);
    }
    const Reduction merged = reduce_instance(inst, 0.9);
    ASSERT_TRUE(merged.reduced);
    EXPECT_EQ(merged.reduced->num_faces(), distinct.size()) << "trial " << trial;
    EXPECT_NEAR(merged.reduced->coverable_weight(), inst.coverable_weight(), 1e-9);
    const Reduction full = reduce_instance(inst, 1.0);
    ASSERT_TRUE(full.reduced);
    EXPECT_LE(full.reduced->num_faces(), distinct.size());
    double reduced_opt = brute_force(*full.reduced, 1.0);
    EXPECT_NEAR(reduced_opt, brute_force(inst, 1.0), 1e-9) << "trial " << trial;
    for (std::size_t j = 0; j < full.reduced->num_views(); ++j) {
      const ViewId original = full.original_view(ViewId(static_cast<std::int32_t>(j)));
      EXPECT_EQ(full.reduced->view_cost[j], inst.view_cost[original.index()]);
      // Each reduced row of the view is the view set of some face the original view sees.
      for (FaceId r : full.reduced->faces_of(ViewId(static_cast<std::int32_t>(j)))) {
        std::vector<std::int32_t> row_views;
        for (ViewId v : full.reduced->views_of(r)) row_views.push_back(full.original_view(v).value());
        bool found = false;
        for (FaceId f : inst.faces_of(original)) {
          std::vector<std::int32_t> vs;
          for (ViewId v : inst.views_of(f)) vs.push_back(v.value());
          found = found || std::includes(vs.begin(), vs.end(), row_views.begin(), row_views.end());
        }
        EXPECT_TRUE(found) << "trial " << trial << " view " << j;
      }
    }
  }
}

TEST(Solvers, IndependentComponentsAreSolvedSeparatelyAndMerged) {
  // Two random instances side by side (disjoint views and faces): at full
  // cover the optimum is the sum of the two optima.
  std::mt19937 rng(21);
  Instance a = random_instance(rng, 9, 20, false), b = random_instance(rng, 8, 20, false);
  Instance both;
  both.view_cost = a.view_cost;
  both.view_cost.insert(both.view_cost.end(), b.view_cost.begin(), b.view_cost.end());
  both.face_weight = a.face_weight;
  both.face_weight.insert(both.face_weight.end(), b.face_weight.begin(), b.face_weight.end());
  both.set_faces = a.set_faces;
  both.set_offsets = a.set_offsets;
  for (std::size_t j = 0; j < b.num_views(); ++j) {
    for (FaceId f : b.faces_of(ViewId(static_cast<std::int32_t>(j)))) both.set_faces.push_back(FaceId(f.value() + 20));
    both.set_offsets.push_back(static_cast<std::int64_t>(both.set_faces.size()));
  }
  both.finalize("both");
  double opt = brute_force(a, 1.0) + brute_force(b, 1.0);
  for (const char* name : {"ilp-cbc", "lagrangian", "local-search"}) {
    Solution s = run(both, name, 1.0, 10, {}, 1, 2000);
    ASSERT_TRUE(verify(both, s).ok) << name;
    EXPECT_GE(s.extra.value("components", 0), 2) << name;
    if (std::string(name) == "ilp-cbc") {
      EXPECT_EQ(s.status, SolveStatus::Optimal);
      EXPECT_DOUBLE_EQ(s.objective, opt);
      ASSERT_TRUE(s.lower_bound.has_value());
      EXPECT_DOUBLE_EQ(*s.lower_bound, opt);
    }
  }
}

TEST(Verify, RejectsMissingCoverageUnknownViewsAndForeignInstances) {
  std::mt19937 rng(11);
  Instance inst = random_instance(rng, 10, 30, true);
  Solution s = run(inst, "greedy", 1.0);
  ASSERT_TRUE(verify(inst, s).ok);
  Solution miss = s;
  miss.selected.pop_back();
  EXPECT_FALSE(verify(inst, miss).ok);
  Solution unknown = s;
  unknown.selected.push_back(ViewId(999));
  EXPECT_FALSE(verify(inst, unknown).ok);
  Solution twice = s;
  twice.selected.push_back(s.selected[0]);
  EXPECT_FALSE(verify(inst, twice).ok);
  Solution foreign = s;
  foreign.instance_fingerprint = "0123456789abcdef";
  EXPECT_FALSE(verify(inst, foreign).ok);
  Solution lied = s;
  lied.objective -= 1;
  EXPECT_FALSE(verify(inst, lied).ok);
}

TEST(Solvers, SameSeedSameAnswerAndParamsValidated) {
  Instance inst = test::small_knot("sphere:60");
  std::mt19937 rng(5);
  Instance small = random_instance(rng, 15, 40, true);
  for (const auto& e : solver_registry())
    for (std::uint64_t seed : {1, 2}) {
      // CBC's answer may depend on where its clock stops it: it gets an
      // instance it proves; the others the knot instance with an iteration limit.
      const Instance& in = e.info.caps.proves_optimality ? small : inst;
      Solution a = run(in, e.info.name, 0.99, 60, {}, seed, 3000), b = run(in, e.info.name, 0.99, 60, {}, seed, 3000);
      EXPECT_EQ(a.selected, b.selected) << e.info.name << " seed " << seed;
      EXPECT_TRUE(verify(in, a).ok) << e.info.name;
    }
  EXPECT_THROW(run(inst, "greedy", 1.0, 10, {"nope=1"}), InputError);
  EXPECT_THROW(run(inst, "lambda-greedy", 1.0, 10, {"lambda=abc"}), InputError);
  EXPECT_THROW(run(inst, "lambda-greedy", 1.0, 10, {"lambda=-1"}), InputError);
  EXPECT_THROW(run(inst, "greedy", 1.5), InputError);
  EXPECT_THROW(run(inst, "greedy", 0.0), InputError);
  EXPECT_THROW(run(inst, "no-such-solver", 1.0), InputError);
}

TEST(Solvers, LagrangianWithinOnePercentOfOrlibOptimaIn10s) {
  for (auto [name, opt] : kOrlibOptima) {
    std::string path = test::shared_data() + "/orlib/" + name + ".txt";
    VP_REQUIRE_SHARED(path);
    Instance inst = read_instance(path);
    RunOptions o;
    o.solver = "lagrangian";
    o.time_limit = 10;
    o.target = opt * 1.01;  // stop once within 1 %
    Solution s = run_solver(inst, name, o);
    EXPECT_LE(s.objective, opt * 1.01) << name;
    ASSERT_TRUE(s.lower_bound.has_value());
    EXPECT_LE(*s.lower_bound, opt) << name;
    EXPECT_TRUE(verify(inst, s).ok) << name;
  }
}

TEST(Solvers, EverySolverHonoursAOneSecondLimitOnAHardInstance) {
  std::string path = test::shared_data() + "/orlib/rail507.txt";
  VP_REQUIRE_SHARED(path);
  Instance inst = read_instance(path);
  for (const auto& e : solver_registry()) {
    RunOptions o;
    o.solver = e.info.name;
    o.time_limit = 1.0;
    Solution s = run_solver(inst, "rail507", o);
    EXPECT_LE(s.time_s, 1.0 + 0.5 * test::time_scale()) << e.info.name;
    EXPECT_TRUE(verify(inst, s).ok) << e.info.name << " " << to_string(s.status);
  }
}

TEST(Solvers, ExternalStopReturnsTheBestSoFar) {
  std::string path = test::shared_data() + "/orlib/scp41.txt";
  VP_REQUIRE_SHARED(path);
  Instance inst = read_instance(path);
  for (const char* name : {"local-search", "annealing", "lagrangian"}) {
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      stop = true;
    });
    RunOptions o;
    o.solver = name;
    o.time_limit = 60;
    o.stop = &stop;
    Solution s = run_solver(inst, "scp41", o);
    stopper.join();
    EXPECT_LT(s.time_s, 2.0 * test::time_scale()) << name;
    EXPECT_TRUE(verify(inst, s).ok) << name;
  }
}

TEST(Solvers, TimeLimitIsHonouredByCbc) {
  std::string path = test::shared_data() + "/orlib/scp41.txt";
  VP_REQUIRE_SHARED(path);
  Instance inst = read_instance(path);
  std::fill(inst.view_cost.begin(), inst.view_cost.end(), 1.0);  // unicost scp41: CBC cannot close it quickly
  inst.finalize("scp41-unicost");
  Solution s = run(inst, "ilp-cbc", 1.0, 1.0);
  EXPECT_LE(s.time_s, 1.0 + 0.5 * test::time_scale());
  EXPECT_TRUE(verify(inst, s).ok);
  ASSERT_TRUE(s.lower_bound.has_value());
  EXPECT_LE(*s.lower_bound, 38.0);  // best known unicost value
}

}  // namespace
}  // namespace vp
