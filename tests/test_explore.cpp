// Exploration (Tamassia et al.): the visibility constraints, the 3-D DDA, the
// descriptor counters, transparency, the BAL reader, PCA alignment, the
// strategies and determinism.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/json.hpp"
#include "core/io.hpp"
#include "explore/descriptor.hpp"
#include "explore/explorer.hpp"
#include "explore/offline.hpp"
#include "explore/pointcloud.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

TEST(Explore, EachVisibilityConstraintOnHandPlacedPoints) {
  CameraModel cam;             // fov 90, near 1, far 30, incidence 70
  Pose h{Vec3::Zero(), 0, 0};  // looking along +x
  EXPECT_TRUE(in_view(cam, h, Vec3(10, 0, 0)));
  EXPECT_TRUE(in_view(cam, h, Vec3(10, 9.9, 0)));    // azimuth 44.7 deg
  EXPECT_FALSE(in_view(cam, h, Vec3(10, 10.2, 0)));  // azimuth 45.6 deg: eq. (1)
  EXPECT_FALSE(in_view(cam, h, Vec3(10, 0, 10.2)));  // elevation beyond fov / 2: eq. (1)
  EXPECT_FALSE(in_view(cam, h, Vec3(-10, 0, 0)));    // behind
  EXPECT_FALSE(in_view(cam, h, Vec3(30.5, 0, 0)));   // resolution: eq. (2)
  EXPECT_FALSE(in_view(cam, h, Vec3(0.5, 0, 0)));    // focus: eq. (3)
  Pose up{Vec3::Zero(), 30 * kPi / 180, 0};          // tilted up 30 deg
  EXPECT_TRUE(in_view(cam, up, Vec3(10, 0, 10.2)));
  // Angle of incidence, eq. (4), and occlusion through the scene.
  std::vector<Vec3> pts{Vec3(10, 0, 0), Vec3(10, 3, 0), Vec3(10, -3, 0)};
  std::vector<Vec3> nrm{Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3::Zero()};  // facing, edge-on, omnidirectional
  SensedScene s(pts, nrm, 4.0, cam);
  auto vis = s.visible_points(cam, h);
  std::set<std::uint32_t> v(vis.begin(), vis.end());
  EXPECT_TRUE(v.count(0));
  EXPECT_FALSE(v.count(1));  // normal at ~73 deg to the direction to the camera > 70
  EXPECT_TRUE(v.count(2));   // no normal: visible from every direction
}

TEST(Explore, OcclusionByOccupiedVoxels) {
  CameraModel cam;
  cam.occluder_points = 3;
  std::vector<Vec3> pts, nrm;
  for (int k = 0; k < 5; ++k) pts.push_back(Vec3(10.5, 0.1 * k, 0.2));  // a wall voxel at x in [8, 12)
  pts.push_back(Vec3(20.5, 0.1, 0.2));                                  // a point behind it
  nrm.assign(pts.size(), Vec3::Zero());
  SensedScene s(pts, nrm, 4.0, cam);
  Pose h{Vec3(0.5, 0.2, 0.2), 0, 0};
  auto vis = s.visible_points(cam, h);
  std::set<std::uint32_t> v(vis.begin(), vis.end());
  EXPECT_EQ(v.size(), 5u);
  EXPECT_FALSE(v.count(5));
}

// The voxels a segment meets, by brute force: the slab test on every voxel.
std::set<std::int64_t> brute_force(const VoxelGrid& g, const Vec3& a, const Vec3& b) {
  std::set<std::int64_t> out;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(g.count()); ++k) {
    Vec3 lo = g.centre(k) - Vec3::Constant(0.5 * g.size), hi = lo + Vec3::Constant(g.size);
    double t0 = 0, t1 = 1;
    bool hit = true;
    for (int i = 0; i < 3 && hit; ++i) {
      double d = b[i] - a[i];
      if (std::abs(d) < 1e-15) {
        hit = a[i] >= lo[i] && a[i] <= hi[i];
        continue;
      }
      double ta = (lo[i] - a[i]) / d, tb = (hi[i] - a[i]) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    // Segments that only graze an edge or a corner are ambiguous; require a positive length inside.
    if (hit && t1 - t0 > 1e-9) out.insert(k);
  }
  return out;
}

TEST(Explore, DdaTraversalMatchesBruteForce) {
  std::vector<Vec3> corners{Vec3(0, 0, 0), Vec3(10, 7, 5)};
  VoxelGrid g = VoxelGrid::around(corners, 1.0, 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-1, 11), uy(-1, 8), uz(-1, 6);
  for (int t = 0; t < 300; ++t) {
    Vec3 a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
    auto walk = traverse(g, a, b);
    std::set<std::int64_t> got(walk.begin(), walk.end());
    EXPECT_EQ(got.size(), walk.size()) << "a voxel visited twice";
    EXPECT_EQ(got, brute_force(g, a, b)) << "segment " << a.transpose() << " -> " << b.transpose();
    // In order: consecutive voxels are face neighbours.
    for (std::size_t k = 1; k < walk.size(); ++k) {
      int x0, y0, z0, x1, y1, z1;
      g.coords(walk[k - 1], x0, y0, z0);
      g.coords(walk[k], x1, y1, z1);
      EXPECT_EQ(std::abs(x1 - x0) + std::abs(y1 - y0) + std::abs(z1 - z0), 1);
    }
  }
}

TEST(Explore, DescriptorCountersOnATwoVoxelScene) {
  // Voxel A (x in [4, 8)) is empty; voxel B (x in [8, 12)) holds 4 points.
  // The camera at x = 1 looks along +x: the rays to B's points cross A completely.
  CameraModel cam;
  cam.occluder_points = 100;  // no occlusion here
  std::vector<Vec3> pts{Vec3(10, 2, 2), Vec3(10.5, 2.2, 2), Vec3(9.5, 1.8, 2.1), Vec3(10, 2, 1.9)};
  std::vector<Vec3> nrm(pts.size(), Vec3::Zero());
  std::vector<Vec3> box{Vec3(0, 0, 0), Vec3(12, 4, 4)};
  SensedScene s(pts, nrm, 4.0, cam);
  s.grid = VoxelGrid::around(box, 4.0, 0.0);  // exactly 3 x 1 x 1 voxels
  s.in_voxel.assign(s.grid.count(), {});
  for (std::uint32_t i = 0; i < pts.size(); ++i)
    s.in_voxel[static_cast<std::size_t>(s.grid.locate(pts[i]))].push_back(i);
  s.occupied.assign(s.grid.count(), 0);
  Descriptor d(s.grid, 45);
  EXPECT_EQ(d.bins(), 32);
  Pose h{Vec3(1, 2, 2), 0, 0};
  auto vis = s.visible_points(cam, h);
  ASSERT_EQ(vis.size(), 4u);
  auto vox = s.visible_voxels(cam, h);
  observe(d, s, h, vis, vox);
  const auto A = s.grid.index(1, 0, 0), B = s.grid.index(2, 0, 0), C0 = s.grid.index(0, 0, 0);
  int bA = d.bin(h.t - s.grid.centre(A)), bB = d.bin(h.t - s.grid.centre(B));
  EXPECT_EQ(d.F(B, bB), 4u);  // all four seen at once
  EXPECT_EQ(d.F(A, bA), 0u);
  EXPECT_EQ(d.T(A, bA), 4u);                               // four rays crossed A completely
  EXPECT_EQ(d.T(B, bB), 0u);                               // the points' own voxel is not penetrated
  EXPECT_EQ(d.T(C0, d.bin(h.t - s.grid.centre(C0))), 0u);  // the camera's voxel
  EXPECT_EQ(d.O(A, bA), 1u);
  EXPECT_EQ(d.O(B, bB), 1u);
  // A second observation: O counts up, F stays the maximum.
  observe(d, s, h, {vis[0]}, vox);
  EXPECT_EQ(d.O(B, bB), 2u);
  EXPECT_EQ(d.F(B, bB), 4u);
  EXPECT_DOUBLE_EQ(d.mu_occ(), 4.0);
}

TEST(Explore, TransparencyFromFrontAndBack) {
  std::vector<Vec3> box{Vec3(0, 0, 0), Vec3(4, 4, 4)};
  VoxelGrid g = VoxelGrid::around(box, 4.0, 0.0);
  Descriptor d(g, 45);
  const int front = d.bin(Vec3(-1, 0.01, 0.05)), back = d.specular(front);
  EXPECT_NE(front, back);
  EXPECT_EQ(d.specular(back), front);
  EXPECT_EQ(back, d.bin(Vec3(1, -0.01, -0.05)));
  d.O(0, back) = 2;
  // Below the threshold tau = 5: only the front's observations count (eq. 13).
  d.T(0, front) = 3;
  d.T(0, back) = 2;
  EXPECT_DOUBLE_EQ(d.cov(0, front, 5), 0.0);
  // Above it the voxel is transparent: seen from the back means seen from the front.
  d.T(0, back) = 3;
  EXPECT_DOUBLE_EQ(d.cov(0, front, 5), 2.0);
}

TEST(Explore, BalReaderOnRealAndMalformedFiles) {
  std::string path = test::shared_data() + "/bal/dubrovnik-3-7-pre.txt";
  if (fs::exists(path)) {
    PointCloud pc = read_bal(path);
    EXPECT_EQ(pc.cameras.size(), 3u);
    EXPECT_EQ(pc.points.size(), 7u);
    std::size_t obs = 0;
    for (const auto& o : pc.observers) obs += o.size();
    EXPECT_EQ(obs, 19u);
    for (const auto& c : pc.cameras) EXPECT_TRUE(c.allFinite());
  } else {
    std::cout << "shared data absent: " << path << " (real-file part skipped)\n";
  }
  // A hand-made file: camera at identity rotation, t = (0, 0, -5) -> centre (0, 0, 5).
  std::string good = "1 1 1\n0 0 1.0 2.0\n0 0 0  0 0 -5  500 0 0\n\n1 2 3\n";
  PointCloud pc = parse_bal(good, "good.txt");
  ASSERT_EQ(pc.cameras.size(), 1u);
  EXPECT_NEAR((pc.cameras[0] - Vec3(0, 0, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR((pc.camera_up[0] - Vec3(0, 1, 0)).norm(), 0, 1e-12);
  struct Case {
    std::string text, expect;
  } bad[] = {{"", "camera count"},
             {"1 1 1\n0 0 1.0 2.0\n0 0 0 0 0 -5 500 0 0\n1 2\n", "line"},
             {"1 1 1\n3 0 1.0 2.0\n0 0 0 0 0 -5 500 0 0\n1 2 3\n", "camera index"},
             {"1 1 1\n0 0 1.0 2.0\n0 0 0 0 0 -5 500 0 0\n1 nan 3\n", "point coordinate"},
             {"1 1 1\n0 0 1.0 2.0\n0 0 0 0 0 -5 500 0 0\n1 2 3 4\n", "unexpected tokens"},
             {"1 99999999 1\n", "need more tokens"},
             {"-1 1 1\n", "camera count"}};
  for (const auto& c : bad) {
    try {
      parse_bal(c.text, "bad.txt");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

TEST(Explore, PlyPointCloudsAreReadWithTheirNormals) {
  auto d = test::temp_dir();
  test::write_text(d / "pts.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                   "end_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 2 3 1 0 0\n");
  PointCloud pc = read_point_file((d / "pts.ply").string());
  ASSERT_EQ(pc.points.size(), 3u);
  EXPECT_NEAR((pc.points[2] - Vec3(0, 2, 3)).norm(), 0, 1e-6);
  EXPECT_NEAR((pc.normals[2] - Vec3(1, 0, 0)).norm(), 0, 1e-6);
  test::write_text(d / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  try {
    read_point_file((d / "bad.ply").string());
    ADD_FAILURE() << "accepted a truncated PLY";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.ply"), std::string::npos) << e.what();
  }
}

TEST(Explore, PcaAlignsATiltedPlane) {
  PointCloud pc;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-10, 10), n(-0.05, 0.05);
  Eigen::Matrix3d R = (Eigen::AngleAxisd(0.6, Vec3(1, 2, 0.5).normalized())).toRotationMatrix();
  for (int k = 0; k < 2000; ++k) pc.points.push_back(R * Vec3(u(rng), 0.6 * u(rng), n(rng)) + Vec3(3, -2, 7));
  // A few points above the plane tell up from down (the "basement" rule).
  for (int k = 0; k < 50; ++k)
    pc.points.push_back(R * Vec3(0.1 * u(rng), 0.1 * u(rng), 3 + 0.1 * u(rng)) + Vec3(3, -2, 7));
  pc.normals.assign(pc.points.size(), Vec3::Zero());
  pc.observers.assign(pc.points.size(), {});
  align_floor_pca(pc);
  double zz = 0;
  for (int k = 0; k < 2000; ++k)
    zz += pc.points[static_cast<std::size_t>(k)].z() * pc.points[static_cast<std::size_t>(k)].z();
  EXPECT_LT(std::sqrt(zz / 2000), 0.2);  // the plane is now z ~ 0 (the bump shifts the mean a little)
  for (std::size_t k = 2000; k < pc.points.size(); ++k) EXPECT_GT(pc.points[k].z(), 1.5);  // up is up
  // With cameras, their mean up decides the sign.
  PointCloud flipped = pc;
  flipped.camera_up = {Vec3(0, 0, -1)};
  EXPECT_TRUE(align_floor_pca(flipped));
  EXPECT_LT(flipped.points[2000].z(), -1.5);
}

// A symmetric scene: four facade walls facing a central square.
ExploreScene square_scene(const ExploreSettings& s) {
  TriMesh m;
  test::add_square(m, 2, 0.0, 40.0, false);  // ground
  for (int axis = 0; axis < 2; ++axis)
    for (double side : {-1.0, 1.0}) test::add_square(m, axis, side * 25, 6.0, side > 0, Vec3(0, 0, 6));
  TriMesh walls;
  walls.vertices = m.vertices;
  walls.triangles.assign(m.triangles.begin() + 2, m.triangles.end());
  PointCloud pc = sample_mesh_points(walls, 2.0, 5, "square");
  PrepareOptions po;
  po.align = false;
  po.clip_percent = 0;
  po.voxel = s.voxel_m;
  PrepareReport rep = prepare_cloud(pc, po);
  return ExploreScene(std::move(pc), rep, s, &m);
}

// Every strategy keeps its invariants on a small symmetric square. There,
// everything is visible from the centre and coordination does not help (it
// loses about 2 points of 88: the shared voxel-level coverage marks a
// voxel-direction covered even when some of its points failed the incidence
// test, which unshared descriptors re-observe); docs/performance.md says so.
// The paper's claim is tested on the large city below.
TEST(Explore, StrategiesKeepTheirInvariantsOnASymmetricScene) {
  ExploreSettings s;
  s.budget_m = 60;
  s.seed = 4;
  ExploreScene sc = square_scene(s);
  ASSERT_GT(sc.cloud.points.size(), 1000u);
  double coord = 0, uncoord = 0;
  for (Strategy st : {Strategy::Coordinated, Strategy::Uncoordinated, Strategy::Random, Strategy::SemiRandom}) {
    ExploreResult r = explore(sc, s, st, 2);
    ASSERT_EQ(r.robots.size(), 2u);
    EXPECT_GT(r.observed_fraction, 0.0) << to_string(st);
    EXPECT_LE(r.observed_fraction, 1.0);
    for (const auto& rb : r.robots) EXPECT_LE(rb.distance, s.budget_m + 1e-9) << to_string(st);
    for (std::size_t k = 1; k < r.curve.size(); ++k) {
      EXPECT_GE(r.curve[k].first, r.curve[k - 1].first);
      EXPECT_GE(r.curve[k].second, r.curve[k - 1].second);
    }
    EXPECT_DOUBLE_EQ(r.curve.back().second, r.observed_fraction);
    if (st == Strategy::Coordinated) coord = r.observed_fraction;
    if (st == Strategy::Uncoordinated) uncoord = r.observed_fraction;
  }
  EXPECT_NEAR(coord, uncoord, 0.05);
  // The offline pipeline (candidate poses -> set cover -> tour) under the same budget.
  OfflineReport rep;
  ExploreResult off = offline_plan(sc, s, 2, "greedy", 8.0, &rep);
  EXPECT_GT(rep.candidates, rep.selected);
  EXPECT_GT(rep.selected, 0u);
  EXPECT_GT(off.observed_fraction, 0.0);
  for (const auto& rb : off.robots) EXPECT_LE(rb.distance, s.budget_m + 1e-9);
  for (std::size_t k = 1; k < off.curve.size(); ++k) EXPECT_GE(off.curve[k].second, off.curve[k - 1].second);
  // In one process, runs do not depend on the runs before them: one robot
  // coordinated twice, and uncoordinated (the same algorithm for one robot).
  ExploreResult a = explore(sc, s, Strategy::Coordinated, 1), b = explore(sc, s, Strategy::Uncoordinated, 1),
                c = explore(sc, s, Strategy::Coordinated, 1);
  EXPECT_EQ(a.observed, c.observed);
  EXPECT_EQ(a.observed, b.observed);
  ASSERT_EQ(a.robots[0].path.size(), c.robots[0].path.size());
  for (std::size_t k = 0; k < a.robots[0].path.size(); ++k) EXPECT_EQ(a.robots[0].path[k], c.robots[0].path[k]);
}

// Tamassia Fig. 5's claim on a large scene: three coordinated robots observe
// more than three uncoordinated ones within the same budget (fixed seed).
TEST(Explore, CoordinationHelpsOnTheCity) {
  auto d = test::temp_dir();
  std::string bin = VPBENCH_BINARY;
  ASSERT_EQ(std::system((bin +
                         " explore --scene city --density 0.2 --robots 3 --strategy all --budget 60 --seed 1 "
                         "--no-plot -q -o " +
                         (d / "sweep").string())
                            .c_str()),
            0);
  std::map<std::string, double> f;
  for (const auto& line : [&] {
         std::vector<std::string> v;
         std::istringstream in(test::read_text(d / "sweep" / "fig5.jsonl"));
         for (std::string l; std::getline(in, l);) v.push_back(l);
         return v;
       }()) {
    auto j = nlohmann::json::parse(line);
    f[j["strategy"].get<std::string>()] = j["observed_fraction"].get<double>();
  }
  ASSERT_EQ(f.size(), 5u);  // the four online strategies and the offline plan
  EXPECT_GT(f["coordinated"], f["uncoordinated"]);
  EXPECT_GT(f["coordinated"], f["random"]);
  EXPECT_TRUE(fs::exists(d / "sweep" / "coordinated-3.json"));
}

// The coordination rule is a switch (Tamassia §IV-B claims whole voxels;
// the default claims the direction bin): recorded in the file, the same for
// one robot (nothing is claimed), a different run for three.
TEST(Explore, CoordinationRuleIsASwitch) {
  auto d = test::temp_dir();
  const std::string bin = VPBENCH_BINARY;
  auto run = [&](const std::string& rule, int robots) {
    const fs::path out = d / fmt::format("{}-{}.json", rule, robots);
    EXPECT_EQ(std::system(fmt::format("{} explore --scene city --density 0.2 --robots {} --budget 60 --seed 1 "
                                      "--coordination {} -q -o {}",
                                      bin, robots, rule, out.string())
                              .c_str()),
              0);
    return nlohmann::json::parse(test::read_text(out));
  };
  const auto voxel3 = run("voxel", 3), bin3 = run("bin", 3), voxel1 = run("voxel", 1), bin1 = run("bin", 1);
  EXPECT_EQ(voxel3["settings"]["coordination"], "voxel");
  EXPECT_EQ(bin3["settings"]["coordination"], "bin");
  EXPECT_EQ(voxel1["observed_fraction"], bin1["observed_fraction"]);
  EXPECT_NE(voxel3["observed_fraction"], bin3["observed_fraction"]);
  EXPECT_EQ(std::system((bin + " explore --scene city --coordination cell -q -o " + (d / "x.json").string() +
                         " 2>/dev/null")
                            .c_str()) >>
                8,
            2);
}

TEST(Explore, SameSeedGivesTheSameFileThroughTheCli) {
  auto d = test::temp_dir();
  std::string bin = VPBENCH_BINARY;
  std::string a = (d / "a.json").string(), b = (d / "b.json").string();
  for (const auto& out : {a, b})
    ASSERT_EQ(std::system(
                  (bin + " explore --scene city --density 0.2 --robots 2 --budget 100 --seed 3 -q -o " + out).c_str()),
              0);
  EXPECT_EQ(test::read_text(a), test::read_text(b));
  nlohmann::json j = parse_json(read_file(a), a);
  EXPECT_EQ(j["format"], "vpbench-explore/1");
  EXPECT_EQ(j["per_robot"].size(), 2u);
  EXPECT_GT(j["observed_fraction"].get<double>(), 0);
  std::string png = (d / "map.png").string();
  ASSERT_EQ(std::system((bin + " render-map " + a + " -o " + png + " --width 300 2>/dev/null").c_str()), 0);
  EXPECT_GT(fs::file_size(png), 500u);
  // Bad input: a malformed BAL file, exit 2, no output.
  test::write_text(d / "bad.txt", "2 2 1\n0 5 1 1\n");
  std::string out = (d / "x.json").string();
  int st = std::system((bin + " explore " + (d / "bad.txt").string() + " -q -o " + out + " 2>/dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(st), 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace vp
