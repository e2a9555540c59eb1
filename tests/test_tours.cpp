// Tours: OMPL paths around obstacles, unreachable views, visit order against
// the exact optimum, the K-robot split, the coverage curve, determinism.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>
#include <regex>

#include "instance/formats.hpp"
#include "solution/verify.hpp"
#include "solvers/solver.hpp"
#include "core/error.hpp"
#include "test_util.hpp"
#include "tours/nav_map.hpp"
#include "tours/order.hpp"
#include "tours/planner.hpp"
#include "tours/tour.hpp"
#include "visibility/extract.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A wall x = 0 (|y|, |z| <= 1), and a closed box around (6, 0, 0).
TriMesh wall_and_box() {
  TriMesh m;
  test::add_square(m, 0, 0.0, 1.0, false);
  test::add_square(m, 0, 0.0, 1.0, true);
  const Vec3 c(6, 0, 0);
  for (int axis = 0; axis < 3; ++axis) {
    test::add_square(m, axis, c[axis] + 1, 1.0, false, c);
    test::add_square(m, axis, c[axis] - 1, 1.0, true, c);
  }
  return m;
}

PlannerSettings aerial(const Aabb& box) {
  PlannerSettings s;
  s.space = TourSpace::Aerial;
  s.safety_radius = 0.1;
  s.bounds = box;
  s.seed = 3;
  return s;
}

TEST(Tours, PathGoesAroundAWallAndEveryStateIsValid) {
  TriMesh m = wall_and_box();
  RayScene scene(m);
  Aabb box;
  box.lo = Vec3(-3, -3, -3);
  box.hi = Vec3(3, 3, 3);
  PathPlanner planner(scene, aerial(box));
  Vec3 a(-2, 0, 0), b(2, 0, 0);
  EXPECT_FALSE(planner.motion_valid(a, b));
  PlannedPath p = planner.plan(a, b);
  ASSERT_TRUE(p.found);
  EXPECT_FALSE(p.straight);
  EXPECT_GT(p.length, (b - a).norm() + 0.5);  // around the wall's edge at distance >= 1
  EXPECT_LT(p.length, 3.0 * (b - a).norm());  // and not absurdly long after simplification
  ASSERT_GE(p.states.size(), 3u);
  EXPECT_EQ(p.states.front(), a);
  EXPECT_EQ(p.states.back(), b);
  double len = 0;
  for (std::size_t k = 0; k < p.states.size(); ++k) {
    EXPECT_TRUE(planner.valid(p.states[k]));
    EXPECT_GE(scene.distance_to_surface(p.states[k], 1.0), 0.1 - 1e-9);
    if (k) {
      EXPECT_TRUE(planner.motion_valid(p.states[k - 1], p.states[k]));
      len += (p.states[k] - p.states[k - 1]).norm();
    }
  }
  EXPECT_NEAR(len, p.length, 1e-9);
  // A free segment is the straight line.
  PlannedPath q = planner.plan(Vec3(-2, 2, 0), Vec3(2, 2, 0));
  ASSERT_TRUE(q.found);
  EXPECT_TRUE(q.straight);
  EXPECT_NEAR(q.length, 4.0, 1e-12);
}

TEST(Tours, EnclosedViewIsReportedUnreachable) {
  TriMesh m = wall_and_box();
  std::vector<View> views(3);
  views[0].position = Vec3(-2, 0, 0);
  views[0].direction = Vec3::UnitX();
  views[1].position = Vec3(2, 0, 0);
  views[1].direction = -Vec3::UnitX();
  views[2].position = Vec3(6, 0, 0);  // inside the box, which no path enters
  views[2].direction = Vec3::UnitZ();
  Camera cam;
  cam.near = 0.01;
  cam.far = 20;
  ExtractOptions eo;
  eo.drop_inside = false;
  Instance inst = extract_instance(m, views, cam, eo);
  ASSERT_EQ(inst.num_views(), 3u);
  Solution sol;
  sol.instance_fingerprint = inst.fingerprint();
  sol.selected = {ViewId(0), ViewId(1), ViewId(2)};
  TourSettings ts;
  ts.planner.safety_radius = 0.1;
  ts.planner.roadmap_samples = 400;
  ts.planner.growth_rounds = 2;
  ts.start = "view:0";
  TourPlan plan = plan_tours(inst, sol, "wall", "sol", ts);
  ASSERT_EQ(plan.unreachable.size(), 1u);
  EXPECT_EQ(plan.unreachable[0], ViewId(2));
  ASSERT_EQ(plan.tours.size(), 1u);
  EXPECT_EQ(plan.tours[0].views.size(), 2u);
  EXPECT_GT(plan.total_length, 4.5);  // view 0 -> view 1 goes around the wall
}

DistanceMatrix euclidean(const std::vector<Vec3>& pts) {
  DistanceMatrix d(pts.size(), std::vector<double>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j) d[i][j] = (pts[i] - pts[j]).norm();
  return d;
}

TEST(Tours, OrderIsNearTheExactOptimumAndNeverWorseThanNearestNeighbour) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 100);
  for (bool closed : {false, true}) {
    double gap_sum = 0;
    const int trials = 40;
    for (int t = 0; t < trials; ++t) {
      std::vector<Vec3> pts(11);  // start + 10 views
      for (auto& p : pts) p = Vec3(u(rng), u(rng), u(rng));
      DistanceMatrix d = euclidean(pts);
      OrderOptions oo;
      oo.closed = closed;
      Ordering ord = order_views(d, oo);
      ASSERT_EQ(ord.tours.size(), 1u);
      std::vector<std::size_t> all(10);
      std::iota(all.begin(), all.end(), 1);
      double nn = route_length(d, nearest_neighbour(d, all), closed);
      double opt = route_length(d, held_karp(d, closed), closed);
      double got = ord.lengths[0];
      EXPECT_LE(got, nn + 1e-9);
      EXPECT_GE(got, opt - 1e-9);
      EXPECT_LE(got, opt * 1.10);
      gap_sum += (got - opt) / opt;
      auto sorted = ord.tours[0];
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(sorted, all);
    }
    EXPECT_LE(gap_sum / trials, 0.02) << (closed ? "closed" : "open");
  }
}

TEST(Tours, KRobotSplitCoversEveryViewOnceAndShortensTheLongest) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<Vec3> pts(25);
  for (auto& p : pts) p = Vec3(u(rng), u(rng), 0);
  DistanceMatrix d = euclidean(pts);
  OrderOptions one;
  double single = order_views(d, one).lengths[0];
  for (int k : {2, 3, 5}) {
    for (auto obj : {TourObjective::MinMax, TourObjective::Sum}) {
      OrderOptions oo;
      oo.robots = k;
      oo.objective = obj;
      Ordering ord = order_views(d, oo);
      ASSERT_EQ(ord.tours.size(), static_cast<std::size_t>(k));
      std::vector<int> count(pts.size(), 0);
      for (const auto& t : ord.tours)
        for (std::size_t v : t) count[v]++;
      EXPECT_EQ(count[0], 0);
      for (std::size_t v = 1; v < pts.size(); ++v) EXPECT_EQ(count[v], 1) << "view " << v;
      for (std::size_t r = 0; r < ord.tours.size(); ++r)
        EXPECT_NEAR(ord.lengths[r], route_length(d, ord.tours[r], false), 1e-9);
      double longest = *std::max_element(ord.lengths.begin(), ord.lengths.end());
      if (obj == TourObjective::MinMax)
        EXPECT_LT(longest, single);
      else
        EXPECT_LE(std::accumulate(ord.lengths.begin(), ord.lengths.end(), 0.0), single + 1e-9);
    }
  }
}

TEST(Tours, CoverageCurveIsMonotoneAndEndsAtTheSolutionsCoverage) {
  Instance inst = read_instance(std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi");
  RunOptions ro;
  ro.solver = "greedy";
  Solution sol = run_solver(inst, "knot", ro);
  ASSERT_TRUE(verify(inst, sol).ok);
  for (int robots : {1, 3}) {
    TourSettings ts;
    ts.robots = robots;
    TourPlan plan = plan_tours(inst, sol, "knot", "sol", ts);
    ASSERT_TRUE(plan.unreachable.empty());
    Evaluation ev = evaluate_tour(inst, to_json(plan, nullptr), EvalOptions{});
    ASSERT_GE(ev.curve.size(), sol.selected.size() + 1);
    for (std::size_t k = 1; k < ev.curve.size(); ++k) {
      EXPECT_GE(ev.curve[k].distance, ev.curve[k - 1].distance);
      EXPECT_GE(ev.curve[k].coverage, ev.curve[k - 1].coverage);
    }
    EXPECT_NEAR(ev.curve.back().coverage, sol.coverage, 1e-9);
    EXPECT_NEAR(ev.curve.back().distance, plan.max_length, 1e-9);
    EXPECT_NEAR(ev.curve.back().total_distance, plan.total_length, 1e-9);
    if (robots == 1) {
      double sum = 0;
      for (std::size_t k = 1; k < ev.curve.size(); ++k) sum += ev.curve[k].distance - ev.curve[k - 1].distance;
      EXPECT_NEAR(sum, plan.total_length, 1e-9);
      // The path polyline has the tour's length.
      double len = 0;
      for (std::size_t k = 1; k < plan.tours[0].path.size(); ++k)
        len += (plan.tours[0].path[k] - plan.tours[0].path[k - 1]).norm();
      EXPECT_NEAR(len, plan.tours[0].length, 1e-6);
    }
    EXPECT_EQ(ev.summary["views"].get<std::size_t>(), sol.selected.size());
  }
}

TEST(Tours, GroundMapBlocksBuildingsAndKeepsTheFloorFree) {
  TriMesh m;
  test::add_square(m, 2, 0.0, 10.0, false);  // floor z = 0
  for (int axis = 0; axis < 2; ++axis) {     // a 2x2x2 building at the origin, z in [0, 2]
    test::add_square(m, axis, 1, 1.0, false, Vec3(0, 0, 1));
    test::add_square(m, axis, -1, 1.0, true, Vec3(0, 0, 1));
  }
  test::add_square(m, 2, 2, 1.0, false);
  Aabb area = m.bounds();
  NavMapOptions no;
  no.cell = 0.1;
  no.robot_radius = 0.3;
  NavMap map(m, area, no);
  EXPECT_FALSE(map.free(0.0, 0.0) && map.free(0.95, 0.0));
  EXPECT_FALSE(map.free(1.2, 0.0));  // within the robot radius of the wall
  EXPECT_TRUE(map.free(1.5, 0.0));
  EXPECT_TRUE(map.free(-5, 5));
  RayScene scene(m);
  PlannerSettings s;
  s.space = TourSpace::Ground;
  s.safety_radius = 0.3;
  s.bounds = area;
  s.nav.cell = 0.1;
  PathPlanner planner(scene, s);
  PlannedPath p = planner.plan(Vec3(-4, 0, 1), Vec3(4, 0, 1));
  ASSERT_TRUE(p.found);
  EXPECT_FALSE(p.straight);
  EXPECT_GT(p.length, 8.0);
  for (const auto& q : p.states) EXPECT_TRUE(map.free(q.x(), q.y()));
}

TEST(Tours, SameSeedGivesIdenticalToursThroughTheCli) {
  auto d = test::temp_dir();
  std::string inst = std::string(VPBENCH_SOURCE_DIR) + "/instances/knot-small-sphere40.vpi";
  std::string bin = VPBENCH_BINARY, sol = (d / "s.json").string();
  ASSERT_EQ(std::system((bin + " solve " + inst + " --solver greedy -q -o " + sol).c_str()), 0);
  json tours[3];
  for (int k = 0; k < 3; ++k) {
    std::string out = (d / ("t" + std::to_string(k) + ".json")).string();
    std::string seed = k < 2 ? "7" : "8";
    ASSERT_EQ(std::system((bin + " tour " + inst + " " + sol + " --robots 2 --seed " + seed + " -q -o " + out).c_str()),
              0);
    tours[k] = read_tour(out);
  }
  EXPECT_EQ(tours[0]["tours"], tours[1]["tours"]);
  EXPECT_EQ(tours[0]["planning"], tours[1]["planning"]);
  // --reproducible: byte-identical files (planning_s written as 0).
  std::string r1 = (d / "r1.json").string(), r2 = (d / "r2.json").string();
  for (const auto& o : {r1, r2})
    ASSERT_EQ(
        std::system((bin + " tour " + inst + " " + sol + " --robots 2 --seed 7 --reproducible -q -o " + o).c_str()), 0);
  EXPECT_EQ(test::read_text(r1), test::read_text(r2));
  // Tour files that break the format are InputErrors (fuzz findings among them:
  // a numeric "format", distances that are not finite).
  json good = tours[0];
  for (auto [key, value] : std::vector<std::pair<std::string, json>>{
           {"format", 64342}, {"total_length", -1.0}, {"instance_fingerprint", 3}, {"unreachable", "none"}}) {
    json t = good;
    t[key] = value;
    EXPECT_THROW(parse_tour(t.dump(), "t.json"), InputError) << key;
  }
  json t = good;
  t["tours"][0]["length"] = "far";
  EXPECT_THROW(parse_tour(t.dump(), "t.json"), InputError);
  const std::string huge =
      std::regex_replace(good.dump(), std::regex("\"total_length\":[-0-9.e+]+"), "\"total_length\":1e999");
  ASSERT_NE(huge, good.dump());
  EXPECT_THROW(parse_tour(huge, "t.json"), InputError);
  // Bad input: a solution of another instance, exit 2, no file.
  std::string other = (d / "other.json").string(), out = (d / "bad.tour.json").string();
  ASSERT_EQ(std::system((bin + " solve " + std::string(VPBENCH_SOURCE_DIR) +
                         "/instances/cube-sphere12.vpi --solver greedy -q -o " + other)
                            .c_str()),
            0);
  int st = std::system((bin + " tour " + inst + " " + other + " -q -o " + out + " 2>/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_FALSE(fs::exists(out));
  st = std::system((bin + " tour " + inst + " " + sol + " --start 1,2 -q -o " + out + " 2>/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
}

}  // namespace
}  // namespace vp
