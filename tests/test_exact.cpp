// The exact solver, the exported models and the bound certificates, each
// against an independent oracle: enumeration of every subset of views, CBC
// reading the exported model files with its own MPS / LP readers, and the
// proven optima of instances/OPTIMA.tsv and OR-Library.
#include <CbcModel.hpp>
#include <OsiClpSolverInterface.hpp>
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "solvers/coverage.hpp"
#include "solvers/model_export.hpp"
#include "campaign/reference.hpp"
#include "solvers/partial_bnb.hpp"
#include "solvers/reduce.hpp"
#include "solvers/solvers.hpp"
#include "visibility/build.hpp"
#include "random_instances.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

struct KnownOptimum {
  std::string file;
  double rcc, optimum;
};

std::vector<KnownOptimum> shipped_optima() {
  const std::string dir = std::string(VPBENCH_SOURCE_DIR) + "/instances/";
  std::ifstream tsv(dir + "OPTIMA.tsv");
  std::vector<KnownOptimum> out;
  std::string line;
  std::getline(tsv, line);
  while (std::getline(tsv, line)) {
    std::istringstream in(line);
    KnownOptimum k;
    in >> k.file >> k.rcc >> k.optimum;
    k.file = dir + k.file;
    out.push_back(k);
  }
  return out;
}

Solution run_exact(const Instance& inst, double rcc, double time_limit, std::vector<std::string> params = {}) {
  RunOptions o;
  o.solver = "exact";
  o.rcc = rcc;
  o.time_limit = time_limit * test::time_scale();
  o.params = std::move(params);
  return run_solver(inst, "test", o);
}

// CBC's branch and bound on a model file read by CoinUtils' own readers.
double cbc_optimum_of_file(const std::string& path, bool lp_format) {
  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  const int errors = lp_format ? (solver.readLp(path.c_str()), 0) : solver.readMps(path.c_str(), "");
  EXPECT_EQ(errors, 0) << path;
  CbcModel model(solver);
  model.setLogLevel(0);
  model.messageHandler()->setLogLevel(0);
  model.branchAndBound();
  EXPECT_TRUE(model.isProvenOptimal()) << path;
  return model.getObjValue();
}

void PrintTo(const KnownOptimum& k, std::ostream* os) {
  *os << std::filesystem::path(k.file).filename().string() << " rcc " << k.rcc << " optimum " << k.optimum;
}

class ShippedOptimum : public ::testing::TestWithParam<KnownOptimum> {};

// One CTest per known optimum: the exported MPS and LP models solve to it in
// CBC, and `exact` proves it with a verified bound.
TEST_P(ShippedOptimum, ModelFilesAndExactReachIt) {
  const KnownOptimum& k = GetParam();
  const Instance inst = read_instance(k.file);
  const auto dir = test::temp_dir();
  const std::string mps = (dir / "model.mps").string(), lp = (dir / "model.lp").string();
  write_cover_model(inst, k.rcc, ModelFormat::Mps, mps);
  write_cover_model(inst, k.rcc, ModelFormat::Lp, lp);
  EXPECT_NEAR(cbc_optimum_of_file(mps, false), k.optimum, 1e-6) << k.file << " rcc " << k.rcc;
  EXPECT_NEAR(cbc_optimum_of_file(lp, true), k.optimum, 1e-6) << k.file << " rcc " << k.rcc;
  const Solution s = run_exact(inst, k.rcc, 120);
  EXPECT_EQ(s.status, SolveStatus::Optimal) << k.file << " rcc " << k.rcc;
  EXPECT_DOUBLE_EQ(s.objective, k.optimum);
  ASSERT_TRUE(s.lower_bound);
  EXPECT_DOUBLE_EQ(*s.lower_bound, k.optimum);
  const Verdict v = verify(inst, s);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems[0]);
  ASSERT_TRUE(v.certified_bound) << "no certificate";
  EXPECT_LE(*v.certified_bound, k.optimum);
}

INSTANTIATE_TEST_SUITE_P(Instances, ShippedOptimum, ::testing::ValuesIn(shipped_optima()),
                         [](const ::testing::TestParamInfo<KnownOptimum>& info) {
                           std::string name = std::filesystem::path(info.param.file).stem().string() + "_rcc" +
                                              std::to_string(static_cast<int>(std::lround(info.param.rcc * 100)));
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// OR-Library files with proven optima: the exported MPS model and `exact`
// both reach them (weighted costs: exact proves them by CBC).
TEST(Exact, OrLibraryOptimaThroughTheMpsModelAndExact) {
  const std::pair<const char*, double> optima[] = {{"scp41", 429}, {"scp51", 253}};
  for (auto [name, optimum] : optima) {
    const std::string path = test::shared_data() + "/orlib/" + name + ".txt";
    VP_REQUIRE_SHARED(path);
    const Instance inst = read_instance(path);
    const std::string mps = (test::temp_dir() / (std::string(name) + ".mps")).string();
    write_cover_model(inst, 1.0, ModelFormat::Mps, mps);
    EXPECT_NEAR(cbc_optimum_of_file(mps, false), optimum, 1e-6) << name;
    const Solution s = run_exact(inst, 1.0, 120);
    EXPECT_EQ(s.status, SolveStatus::Optimal) << name;
    EXPECT_DOUBLE_EQ(s.objective, optimum) << name;
    EXPECT_TRUE(verify(inst, s).ok) << name;
  }
}

// On random instances at full and partial cover, unit and weighted costs,
// exact's optimum equals enumeration's, with every method where it applies.
TEST(Exact, EqualsEnumerationOnRandomInstances) {
  std::mt19937 rng(71);
  for (int trial = 0; trial < 24; ++trial) {
    const bool unit = trial % 2 == 0;
    const Instance inst = random_instance(rng, 8 + trial % 9, 30, unit);
    for (double rcc : {1.0, 0.8, 0.95}) {
      const double opt = brute_force(inst, rcc);
      std::vector<std::string> methods = {"method=auto", "method=cbc"};
      if (unit) {
        methods.push_back("method=sat");
        methods.push_back("method=bnb");
      }
      for (const auto& m : methods) {
        const Solution s = run_exact(inst, rcc, 30, {m, "warm_share=0"});
        EXPECT_EQ(s.status, SolveStatus::Optimal)
            << "trial " << trial << " rcc " << rcc << " " << m << " " << s.extra.dump();
        EXPECT_NEAR(s.objective, opt, 1e-9) << "trial " << trial << " rcc " << rcc << " " << m;
        const Verdict v = verify(inst, s);
        EXPECT_TRUE(v.ok) << "trial " << trial << " " << m << ": " << (v.problems.empty() ? "" : v.problems[0]);
      }
    }
  }
}

// The branch and bound's answer to "a cover of at most k views?" at every k
// and several covers, with and without LP multipliers, and with the
// multipliers re-optimised at shallow nodes, equals enumeration's, with one
// worker or two; a cover it returns meets the target within k views. Faces
// seen by up to six views, so that the bounds and both kinds of branch are
// exercised.
TEST(PartialBnb, AnswersEqualEnumeration) {
  std::mt19937 rng(29);
  for (int trial = 0; trial < 16; ++trial) {
    const int n = 10 + trial % 7;
    Instance inst = random_instance(rng, n, 40, true);
    std::vector<std::vector<FaceId>> sets(n);
    for (int j = 0; j < n; ++j)
      for (FaceId f : inst.faces_of(ViewId(j))) sets[j].push_back(f);
    for (int i = 0; i < 40; ++i)
      for (int extra = static_cast<int>(rng() % 4); extra > 0; --extra) sets[rng() % n].push_back(FaceId(i));
    Instance dense;
    for (auto& set : sets) {
      std::sort(set.begin(), set.end());
      set.erase(std::unique(set.begin(), set.end()), set.end());
      dense.view_cost.push_back(1.0);
      dense.set_faces.insert(dense.set_faces.end(), set.begin(), set.end());
      dense.set_offsets.push_back(static_cast<std::int64_t>(dense.set_faces.size()));
    }
    dense.face_weight = inst.face_weight;
    dense.finalize("dense random");
    for (double rcc : {0.6, 0.85, 0.97, 1.0}) {
      const double opt = brute_force(dense, rcc);
      const Problem p{dense, rcc, required_weight(dense.coverable_weight(), rcc)};
      const Termination term(60);
      Progress progress(term, false);
      const auto lp = lp_bound(dense, rcc, term);
      ASSERT_TRUE(lp);
      for (const std::vector<double>& u : {std::vector<double>{}, lp->multipliers})
        for (int depth : {0, 3})
          for (int k = 1; k <= n; ++k) {
            const BnbOptions one{.subgradient_depth = depth};
            const BnbAnswer a = partial_cover_bnb(p, k, {}, u, term, progress, one);
            ASSERT_NE(a.kind, BnbAnswer::Kind::Stopped);
            EXPECT_EQ(a.kind == BnbAnswer::Kind::Cover, opt <= k)
                << "trial " << trial << " rcc " << rcc << " k " << k << " optimum " << opt << " duals " << !u.empty()
                << " subgradient depth " << depth;
            // Two workers give the single thread's answer, and the same
            // node count on every run.
            const BnbOptions two_workers{.workers = 2, .subgradient_depth = depth};
            const BnbAnswer two = partial_cover_bnb(p, k, {}, u, term, progress, two_workers);
            EXPECT_EQ(two.kind, a.kind) << "trial " << trial << " rcc " << rcc << " k " << k;
            EXPECT_EQ(two.cover, a.cover) << "trial " << trial << " rcc " << rcc << " k " << k;
            EXPECT_EQ(partial_cover_bnb(p, k, {}, u, term, progress, two_workers).nodes, two.nodes);
            if (a.kind != BnbAnswer::Kind::Cover) continue;
            EXPECT_LE(a.cover.size(), static_cast<std::size_t>(k));
            CoverState st(dense);
            for (ViewId v : a.cover) st.select(v);
            EXPECT_GE(st.covered(), p.required) << "trial " << trial << " rcc " << rcc << " k " << k;
          }
    }
  }
}

// The branch and bound on a large partial-cover instance (knot sphere:300,
// 20 917 distinct rows: a node reads thousands) stops at the time limit.
TEST(Exact, PartialCoverSearchEndsAtTheTimeLimit) {
  const Instance inst = build_instance({.scene = "knot", .views = "sphere:300"});
  const Solution s = run_exact(inst, 0.99, 3.0);
  EXPECT_LE(s.time_s, (3.0 + 0.1) * test::time_scale());
  EXPECT_TRUE(verify(inst, s).ok);
  ASSERT_TRUE(s.lower_bound);
  EXPECT_LE(*s.lower_bound, 9);  // the best known cover (bench/suite/REFERENCE.tsv)
}

// Of records with equal bounds, the reference keeps the one proved fastest
// (a row's seconds say how long the proof takes); a higher bound wins
// whatever its time.
TEST(Reference, EqualBoundsKeepTheFastestProof) {
  auto rec = [](double bound, double wall, const char* proof) {
    return nlohmann::json{{"instance", "i"},  {"rcc", 0.99},          {"status", "OPTIMAL"},
                          {"label", "exact"}, {"objective", 9.0},     {"lower_bound", bound},
                          {"wall_s", wall},   {"bound_proof", proof}, {"instance_fingerprint", "f"}};
  };
  Reference r = reference_from_records({rec(9, 1230, "slow"), rec(9, 582, "fast"), rec(8, 10, "weaker")});
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_EQ(*r.rows[0].lower_bound, 9);
  EXPECT_DOUBLE_EQ(r.rows[0].seconds, 582);
  EXPECT_EQ(r.rows[0].bound_by, "exact: fast");
  r = reference_from_records({rec(8, 10, "weaker"), rec(9, 1230, "slow")});
  EXPECT_DOUBLE_EQ(r.rows[0].seconds, 1230);
}

// A committed reference brought up to date by newer records: a greater
// bound replaces the base's (and may prove the row), a larger cover does
// not replace a smaller one, rows of either side are kept, and a row whose
// fingerprint differs is refused, naming it.
TEST(Reference, MergingKeepsTheBetterOfBaseAndRecords) {
  auto rec = [](const char* inst, double objective, double bound, const char* fp) {
    return nlohmann::json{{"instance", inst},          {"rcc", 0.99},
                          {"status", "TIME_LIMIT"},    {"label", "exact"},
                          {"objective", objective},    {"lower_bound", bound},
                          {"wall_s", 6000.0},          {"bound_proof", "branch and bound"},
                          {"instance_fingerprint", fp}};
  };
  const Reference base = reference_from_records({rec("knot", 9, 7, "k"), rec("bunny", 7, 6, "b")});
  const Reference fresh = reference_from_records({rec("knot", 10, 8, "k"), rec("city", 16, 16, "c")});
  const Reference merged = merge_reference(base, fresh);
  ASSERT_EQ(merged.rows.size(), 3u);
  const ReferenceRow* knot = merged.find("knot", 0.99);
  ASSERT_TRUE(knot);
  EXPECT_EQ(*knot->best_known, 9);
  EXPECT_EQ(*knot->lower_bound, 8);
  EXPECT_FALSE(knot->proven);
  EXPECT_EQ(*merged.find("bunny", 0.99)->lower_bound, 6);
  EXPECT_TRUE(merged.find("city", 0.99)->proven);
  const Reference other = reference_from_records({rec("knot", 9, 9, "another")});
  try {
    merge_reference(base, other);
    ADD_FAILURE() << "a fingerprint mismatch was merged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("knot at rcc 0.99"), std::string::npos) << e.what();
  }
}

TEST(Exact, SatMethodRefusesWeightedCosts) {
  std::mt19937 rng(5);
  const Instance weighted = random_instance(rng, 8, 20, false);
  EXPECT_THROW(run_exact(weighted, 1.0, 5, {"method=sat"}), InputError);
}

// A run ended by its time limit still returns a verified cover and a bound no
// greater than the optimum (knot sphere:40 at full cover, optimum 12).
TEST(Exact, TimeLimitedRunReturnsAVerifiedCoverAndAValidBound) {
  const Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  const Solution s = run_exact(inst, 1.0, 0.3);
  EXPECT_TRUE(verify(inst, s).ok);
  EXPECT_GE(s.objective, 12);
  ASSERT_TRUE(s.lower_bound);
  EXPECT_LE(*s.lower_bound, 12);
}

// Every bound needs what proves it: the certificate's L(u) is recomputed, a
// bound beyond it needs a named search proof, and a tampered certificate fails.
TEST(Verify, LowerBoundsNeedACertificateOrANamedProof) {
  std::mt19937 rng(9);
  const Instance inst = random_instance(rng, 10, 30, true);
  RunOptions o;
  o.solver = "lagrangian";
  o.time_limit = 5;
  o.iteration_limit = 200;
  Solution s = run_solver(inst, "random", o);
  ASSERT_TRUE(s.lower_bound);
  ASSERT_TRUE(s.certificate);
  Verdict v = verify(inst, s);
  ASSERT_TRUE(v.ok) << v.problems[0];
  ASSERT_TRUE(v.certified_bound);
  EXPECT_LE(*s.lower_bound, *v.certified_bound);

  Solution beyond = s;
  beyond.lower_bound = *v.certified_bound + 1;
  beyond.selected.clear();  // a large enough objective: every view
  for (std::size_t j = 0; j < inst.num_views(); ++j) beyond.selected.push_back(ViewId(static_cast<std::int32_t>(j)));
  beyond.objective = static_cast<double>(inst.num_views());
  beyond.coverage = 1.0;
  beyond.status = SolveStatus::Feasible;
  EXPECT_FALSE(verify(inst, beyond).ok) << "a bound above its certificate with no proof";
  beyond.bound_proof = "sat (CaDiCaL)";
  EXPECT_TRUE(verify(inst, beyond).ok);

  Solution tampered = s;
  tampered.certificate->value += 0.5;
  EXPECT_FALSE(verify(inst, tampered).ok) << "recorded L(u) no longer matches";

  Solution foreign = s;
  foreign.certificate->multipliers.emplace_back(FaceId(static_cast<std::int32_t>(inst.num_faces())), 1.0);
  EXPECT_FALSE(verify(inst, foreign).ok) << "a face the instance does not have";

  Solution bare = s;
  bare.certificate.reset();
  EXPECT_FALSE(verify(inst, bare).ok) << "a bound with neither certificate nor proof";
}

// At full cover a cover pays an integral cost in every independent
// component: two disjoint triangles (LP 1.5 each, optimum 2 each) certify
// 4, where L(u) = 3 rounded up would certify only 3; at partial cover the
// components are not independent (one knapsack), and 3 it is.
TEST(Verify, FullCoverBoundsRoundUpComponentByComponent) {
  const Instance inst =
      parse_orlib_scp("6 6\n1 1 1 1 1 1\n2 1 3\n2 1 2\n2 2 3\n2 4 6\n2 4 5\n2 5 6\n", "triangles.scp");
  const std::vector<double> u(6, 0.5);
  EXPECT_NEAR(lagrangian_bound(inst, 1.0, u), 3.0, 1e-6);
  EXPECT_EQ(certified_bound(inst, 1.0, u), 4.0);
  EXPECT_EQ(certified_bound(inst, 0.99, u), 3.0);
  Solution s;
  s.instance_fingerprint = inst.fingerprint();
  s.rcc = 1.0;
  s.selected = {ViewId(0), ViewId(1), ViewId(3), ViewId(4)};
  s.objective = 4;
  s.coverage = 1;
  s.status = SolveStatus::Optimal;
  s.lower_bound = 4;
  BoundCertificate cert;
  for (std::int32_t f = 0; f < 6; ++f) cert.multipliers.emplace_back(FaceId(f), 0.5);
  cert.value = lagrangian_bound(inst, 1.0, u);
  s.certificate = cert;
  const Verdict v = verify(inst, s);
  EXPECT_TRUE(v.ok) << (v.problems.empty() ? "" : v.problems[0]);
  EXPECT_EQ(v.certified_bound, 4.0);
}

// L(u) is a lower bound for any u >= 0, at full and partial cover, and so
// is what it certifies, rounded up component by component: checked against
// enumeration with random multipliers.
TEST(Verify, LagrangianBoundOfAnyMultipliersIsBelowTheOptimum) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> uni(0, 0.6);
  for (int trial = 0; trial < 20; ++trial) {
    const Instance inst = random_instance(rng, 9, 25, trial % 2 == 0);
    for (double rcc : {1.0, 0.7}) {
      const double opt = brute_force(inst, rcc);
      for (int k = 0; k < 10; ++k) {
        std::vector<double> u(inst.num_faces());
        for (double& x : u) x = uni(rng);
        EXPECT_LE(lagrangian_bound(inst, rcc, u), opt + 1e-9) << "trial " << trial << " rcc " << rcc;
        EXPECT_LE(certified_bound(inst, rcc, u), opt + 1e-9) << "trial " << trial << " rcc " << rcc;
      }
    }
  }
}

// After the full-cover reduction no row's views contain another row's views,
// and no view's rows are contained in a view's of no greater cost.
TEST(Reduce, RemovesEveryDominatedRowAndColumn) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 12; ++trial) {
    const Instance inst = random_instance(rng, 12, 60, trial % 2 == 0);
    const Reduction red = reduce_instance(inst, 1.0);
    ASSERT_TRUE(red.reduced);
    const Instance& r = *red.reduced;
    EXPECT_TRUE(red.stats.complete);
    auto views = [&](std::size_t i) {
      std::vector<std::int32_t> vs;
      for (ViewId v : r.views_of(FaceId(static_cast<std::int32_t>(i)))) vs.push_back(v.value());
      return vs;
    };
    for (std::size_t a = 0; a < r.num_faces(); ++a)
      for (std::size_t b = 0; b < r.num_faces(); ++b) {
        if (a == b) continue;
        const auto va = views(a), vb = views(b);
        EXPECT_FALSE(std::includes(va.begin(), va.end(), vb.begin(), vb.end())) << "row " << a << " contains " << b;
      }
    for (std::size_t j = 0; j < r.num_views(); ++j)
      for (std::size_t k = 0; k < r.num_views(); ++k) {
        if (j == k || r.view_cost[k] > r.view_cost[j]) continue;
        const auto fj = r.faces_of(ViewId(static_cast<std::int32_t>(j)));
        const auto fk = r.faces_of(ViewId(static_cast<std::int32_t>(k)));
        EXPECT_FALSE(std::includes(fk.begin(), fk.end(), fj.begin(), fj.end())) << "view " << j << " within " << k;
      }
    EXPECT_NEAR(brute_force(r, 1.0), brute_force(inst, 1.0), 1e-9);
  }
}

// The multipliers of a reduced instance, lifted to the original faces, prove
// the same bound there.
TEST(Reduce, LiftedMultipliersKeepTheirBound) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uni(0, 0.5);
  for (int trial = 0; trial < 10; ++trial) {
    const Instance inst = random_instance(rng, 10, 40, trial % 2 == 0);
    for (double rcc : {1.0, 0.85}) {
      const Reduction red = reduce_instance(inst, rcc);
      std::vector<double> u(red.reduced->num_faces());
      for (double& x : u) x = uni(rng);
      // Equal up to the verifier's relative tolerance on the target, which
      // applies to the original's larger coverable weight.
      EXPECT_NEAR(lagrangian_bound(inst, rcc, red.lift_multipliers(inst, u)), lagrangian_bound(*red.reduced, rcc, u),
                  1e-6)
          << "trial " << trial << " rcc " << rcc;
    }
  }
}

TEST(ExactModels, RefusesAnInstanceWithNothingToCover) {
  Instance inst;
  inst.view_cost = {1.0};
  inst.face_weight = {1.0};
  inst.set_offsets = {0, 0};
  inst.finalize("empty view");
  const std::string out = (test::temp_dir() / "nothing.mps").string();
  EXPECT_THROW(write_cover_model(inst, 1.0, ModelFormat::Mps, out), InputError);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(test::run_cmd(test::vpbench() + " convert " + std::string(VPBENCH_SOURCE_DIR) +
                          "/instances/cube-sphere12.vpi " + out + " --rcc 1.5"),
            2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// The suite end to end on a small scene: build, a campaign with exact,
// reference values derived from it (proven), and a reference whose
// fingerprint differs refused by `suite build` and warned about by `report`.
TEST(Suite, BuildDeriveReferenceAndCheckFingerprints) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_dir() / "suite";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path suite = dir / "suite.json";
  test::write_text(suite, R"({"format": "vpbench-campaign/1", "name": "mini-suite",
    "instances": [{"name": "cube-s12", "scene": "cube", "views": "sphere:12"}],
    "solvers": [{"solver": "exact"}], "rcc": [0.99, 1.0], "time_limit": 30})");
  const std::string bin = test::vpbench();
  ASSERT_EQ(test::run_cmd(bin + " suite build " + suite.string() + " -o " + (dir / "built").string()), 0);
  EXPECT_TRUE(fs::exists(dir / "built" / "cube-s12.vpi"));
  EXPECT_NE(test::read_text(dir / "built" / "suite.tsv").find("cube-s12"), std::string::npos);
  ASSERT_EQ(test::run_cmd(bin + " compare " + suite.string() + " -o " + (dir / "runs").string() + " -q"), 0);
  const fs::path ref = dir / "REFERENCE.tsv";
  ASSERT_EQ(test::run_cmd(bin + " suite reference " + (dir / "runs").string() + " -o " + ref.string()), 0);
  const std::string text = test::read_text(ref);
  EXPECT_NE(text.find("cube-s12\t"), std::string::npos) << text;
  EXPECT_NE(text.find("\tyes\t"), std::string::npos) << "exact proves the 12-view cube: " << text;
  // Now beside the suite file: suite build checks against it and passes.
  ASSERT_EQ(test::run_cmd(bin + " suite build " + suite.string() + " -o " + (dir / "again").string()), 0);

  std::string wrong = text;
  const std::size_t at = wrong.find("cube-s12\t") + std::string("cube-s12\t").size();
  wrong.replace(at, 16, "0123456789abcdef");
  test::write_text(ref, wrong);
  EXPECT_EQ(test::run_cmd(bin + " suite build " + suite.string() + " -o " + (dir / "refused").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "refused" / "cube-s12.vpi"));
  const fs::path err = dir / "report-stderr.txt";
  ASSERT_EQ(std::system((bin + " report " + (dir / "runs").string() + " -o " + (dir / "rep").string() +
                         " --no-plots --reference " + ref.string() + " 2> " + err.string())
                            .c_str()),
            0);
  const std::string warning = test::read_text(err);
  EXPECT_NE(warning.find("cube-s12"), std::string::npos) << warning;
  EXPECT_NE(warning.find("no gap"), std::string::npos) << warning;
}

}  // namespace
}  // namespace vp

namespace vp {
namespace {

// The shipped reference values stay valid only while extraction reproduces
// the suite's instances: every instance built here must have the fingerprint
// REFERENCE.tsv records (the shared meshes are skipped where absent).
TEST(Suite, ShippedInstancesHaveTheReferenceFingerprints) {
  const std::string dir = (test::temp_dir() / "shipped-suite").string();
  EXPECT_EQ(test::run_cmd(test::vpbench() + " suite build " + std::string(VPBENCH_SOURCE_DIR) +
                          "/bench/suite/suite.json -o " + dir),
            0)
      << "a fingerprint differs from bench/suite/REFERENCE.tsv (see stderr.log)";
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "knot-s300.vpi"));
}

}  // namespace
}  // namespace vp
