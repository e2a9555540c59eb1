#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <random>

#include "core/error.hpp"
#include "instance/formats.hpp"
#include "mesh/mesh.hpp"
#include "mesh/scenes.hpp"
#include "test_util.hpp"
#include "views/views.hpp"
#include "visibility/build.hpp"
#include "visibility/extract.hpp"

namespace vp {
namespace {

View axis_view(int axis, double sign, double dist) {
  View v;
  v.position = Vec3::Zero();
  v.position[axis] = sign * dist;
  v.direction = -v.position.normalized();
  v.up = axis == 2 ? Vec3::UnitY() : Vec3::UnitZ();
  return v;
}

std::vector<View> six_views(double dist) {
  std::vector<View> vs;
  for (int a = 0; a < 3; ++a)
    for (double s : {1.0, -1.0}) vs.push_back(axis_view(a, s, dist));
  return vs;
}

Camera camera(double near, double far, double incidence = 70) {
  Camera c;
  c.hfov_deg = 60;
  c.vfov_deg = 60;
  c.near = near;
  c.far = far;
  c.incidence_deg = incidence;
  c.width = 64;
  c.height = 64;
  return c;
}

TEST(Visibility, CubeFacesAreSeenExactlyByTheViewTheyFace) {
  TriMesh cube = make_scene("cube", {0.0625, 1});
  ASSERT_EQ(cube.num_faces(), 12u);
  RayScene scene(cube);
  auto seen = visible_faces(scene, six_views(5), camera(0.1, 20), {});
  const auto& g = scene.faces();
  std::size_t total = 0;
  for (std::size_t v = 0; v < 6; ++v) {
    ASSERT_EQ(seen[v].size(), 2u) << "view " << v;
    Vec3 towards_camera = -six_views(5)[v].direction;
    for (FaceId f : seen[v]) EXPECT_GT(g.normal[f.index()].dot(towards_camera), 0.999);
    total += seen[v].size();
  }
  EXPECT_EQ(total, 12u);
}

TEST(Visibility, IncidenceLimitDecidesObliqueFaces) {
  TriMesh cube = make_scene("cube", {0.0625, 1});
  RayScene scene(cube);
  View v;
  v.position = Vec3(4, 0, 4);  // 45 degrees from the +x and +z faces
  v.direction = -v.position.normalized();
  auto wide = visible_faces(scene, {v}, camera(0.1, 20, 60), {});
  auto narrow = visible_faces(scene, {v}, camera(0.1, 20, 30), {});
  EXPECT_EQ(wide[0].size(), 4u);  // both faces, two triangles each
  EXPECT_TRUE(narrow[0].empty());
}

TEST(Visibility, APlateHiddenBehindAnotherIsNotSeen) {
  TriMesh m;
  test::add_square(m, 2, 0.0, 1.0, false);  // lower plate, facing up
  test::add_square(m, 2, 1.0, 1.5, false);  // upper plate, larger, facing up
  RayScene scene(m);
  View v = axis_view(2, 1.0, 5);
  auto seen = visible_faces(scene, {v}, camera(0.1, 20), {});
  ASSERT_EQ(seen[0].size(), 2u);
  for (FaceId f : seen[0]) EXPECT_GE(f.value(), 2) << "the lower plate is occluded";
  // Without the upper plate the lower one is visible.
  TriMesh alone;
  test::add_square(alone, 2, 0.0, 1.0, false);
  RayScene s2(alone);
  EXPECT_EQ(visible_faces(s2, {v}, camera(0.1, 20), {})[0].size(), 2u);
}

TEST(Visibility, NearAndFarLimits) {
  TriMesh cube = make_scene("cube", {0.0625, 1});
  RayScene scene(cube);
  View v = axis_view(0, 1.0, 5);  // the +x face is 4 away
  EXPECT_EQ(visible_faces(scene, {v}, camera(0.1, 10), {})[0].size(), 2u);
  EXPECT_TRUE(visible_faces(scene, {v}, camera(0.1, 3.5), {})[0].empty()) << "beyond far (resolution, eq. 2)";
  EXPECT_TRUE(visible_faces(scene, {v}, camera(4.5, 10), {})[0].empty()) << "inside near (focus, eq. 3)";
}

TEST(Visibility, FacesAndPixelsModesAgreeOnSimpleScenes) {
  TriMesh cube = make_scene("cube", {0.25, 1});  // 4 x 4 cells a side
  RayScene scene(cube);
  ExtractOptions faces, pixels;
  pixels.mode = SamplingMode::Pixels;
  auto a = visible_faces(scene, six_views(6), camera(0.1, 20), faces);
  auto b = visible_faces(scene, six_views(6), camera(0.1, 20), pixels);
  for (std::size_t v = 0; v < 6; ++v) {
    EXPECT_EQ(a[v].size(), 32u);
    EXPECT_EQ(a[v], b[v]) << "view " << v;
  }
}

TEST(Visibility, TiltedCameraFrustum) {
  // Small plates on a circle of radius 10 around the camera, each facing it,
  // at bearings -55, -45, ..., 55 degrees; the camera looks at bearing 20 with
  // a 60-degree horizontal field of view: it sees bearings -5 .. 45.
  TriMesh m;
  std::vector<double> bearings;
  for (int b = -55; b <= 55; b += 10) bearings.push_back(b);
  for (double b : bearings) {
    double a = b * std::numbers::pi / 180;
    Vec3 c(10 * std::cos(a), 10 * std::sin(a), 0);
    Vec3 n = -c.normalized(), u = Vec3::UnitZ().cross(n).normalized(), w = n.cross(u);
    auto base = static_cast<std::int32_t>(m.vertices.size());
    for (auto [x, y] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) m.vertices.push_back(c + 0.3 * (x * u + y * w));
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  RayScene scene(m);
  View v;
  v.position = Vec3::Zero();
  double yaw = 20 * std::numbers::pi / 180;
  v.direction = Vec3(std::cos(yaw), std::sin(yaw), 0);
  Camera c = camera(0.1, 50);
  c.vfov_deg = 45;
  auto seen = visible_faces(scene, {v}, c, {});
  std::vector<FaceId> expect;
  for (std::size_t k = 0; k < bearings.size(); ++k)
    if (bearings[k] > -10 && bearings[k] < 50) {
      expect.push_back(FaceId(static_cast<std::int32_t>(2 * k)));
      expect.push_back(FaceId(static_cast<std::int32_t>(2 * k + 1)));
    }
  EXPECT_EQ(seen[0], expect);
  // Pitched up by 40 degrees the 45-degree vertical field misses them all.
  double pitch = 40 * std::numbers::pi / 180;
  v.direction = Vec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  EXPECT_TRUE(visible_faces(scene, {v}, c, {})[0].empty());
}

TEST(Visibility, ViewsInsideTheSolidOrTooCloseAreDropped) {
  TriMesh cube = make_scene("cube", {0.0625, 1});
  std::vector<View> views = six_views(5);
  View inside = axis_view(0, 1.0, 0.5);
  View close = axis_view(1, 1.0, 1.05);
  views.push_back(inside);
  views.push_back(close);
  ExtractStats st;
  Instance inst = extract_instance(cube, views, camera(0.2, 20), {}, &st);
  EXPECT_EQ(inst.num_views(), 6u);
  EXPECT_EQ(st.dropped_inside, 1u);
  EXPECT_EQ(st.dropped_close, 1u);
}

TEST(Visibility, ExtractionIsIdenticalForOneAndTwoThreads) {
  TriMesh knot = make_scene("knot", {0.5, 1});
  auto views = generate_views("sphere:60", knot);
  Camera c;
  c.near = -1;
  resolve_camera_limits(c, knot.bounds());
  ExtractOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.samples = two.samples = 3;
  std::string a = vpi_text(extract_instance(knot, views, c, one));
  std::string b = vpi_text(extract_instance(knot, views, c, two));
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 1000u);
}

// The faces a view sees by the plain definition: every face's centroid
// tested against eq. 1-4 and one occlusion ray each, no grouping, no order.
std::vector<FaceId> seen_by_definition(const RayScene& scene, const View& v, const Camera& c) {
  const TriMesh& m = scene.mesh();
  const CameraFrame f = camera_frame(v);
  const double deg = std::numbers::pi / 180, th = std::tan(0.5 * c.hfov_deg * deg),
               tv = std::tan(0.5 * c.vfov_deg * deg), ci = std::cos(c.incidence_deg * deg);
  std::vector<Ray> rays;
  std::vector<FaceId> face;
  for (std::size_t k = 0; k < m.num_faces(); ++k) {
    const auto& t = m.triangles[k];
    Vec3 x = 1.0 / 3 * m.vertices[t[0]] + 1.0 / 3 * m.vertices[t[1]] + 1.0 / 3 * m.vertices[t[2]];
    Vec3 r = x - v.position;
    double d = r.norm(), z = r.dot(f.forward);
    if (!(d > c.near && d < c.far) || z <= 0 || std::abs(r.dot(f.right)) > z * th || std::abs(r.dot(f.up)) > z * tv ||
        !(-scene.faces().normal[k].dot(r) > ci * d))
      continue;
    rays.push_back(Ray{v.position, (x - v.position) / d, d - scene.epsilon()});
    face.push_back(FaceId(static_cast<std::int32_t>(k)));
  }
  std::vector<std::uint8_t> blocked;
  scene.occluded(rays, blocked);
  std::vector<FaceId> out;
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (!blocked[i]) out.push_back(face[i]);
  return out;
}

// Extraction skips groups of faces that cannot pass the camera model and
// orders the rest for locality; neither may change what a view sees. Checked
// against the definition on a mesh in its grid order and the same mesh with
// its faces shuffled (which extraction re-orders), with wide and narrow
// cameras, and with the rays traced in packets.
TEST(Visibility, GroupCullingAndPacketsLeaveTheInstanceUnchanged) {
  TriMesh knot = make_scene("knot", {0.5, 1});
  TriMesh shuffled = knot;
  std::mt19937 rng(7);
  std::shuffle(shuffled.triangles.begin(), shuffled.triangles.end(), rng);
  for (const TriMesh* mesh : {&knot, &shuffled}) {
    RayScene scene(*mesh);
    auto views = generate_views("sphere:40", *mesh);
    for (double scale : {1.0, 0.35}) {
      Camera c;
      c.near = -1;
      resolve_camera_limits(c, mesh->bounds());
      c.hfov_deg *= scale;
      c.vfov_deg *= scale;
      c.far *= 0.5 + scale / 2;
      c.incidence_deg = scale < 1 ? 45 : 70;
      ExtractOptions single, packet;
      packet.cast = RayScene::Cast::Packet;
      auto a = visible_faces(scene, views, c, single);
      auto b = visible_faces(scene, views, c, packet);
      std::size_t total = 0;
      for (std::size_t v = 0; v < views.size(); ++v) {
        auto want = seen_by_definition(scene, views[v], c);
        ASSERT_EQ(a[v], want) << "view " << v << ", fov scale " << scale;
        ASSERT_EQ(b[v], want) << "packets, view " << v << ", fov scale " << scale;
        total += want.size();
      }
      EXPECT_GT(total, 20 * views.size()) << "the cameras should see something";
    }
  }
}

// A split extraction (extract --shard I/N, then join) gives the instance one
// run writes, byte for byte, with views dropped inside the solid and too
// close to it counted over the shards; parts missing, repeated or from
// another extraction are refused by name.
TEST(Visibility, FourShardsJoinToTheSingleRun) {
  ExtractSpec spec{.scene = "knot", .views = "sphere:200,radius=0.6"};
  const Instance one = build_instance(spec);
  EXPECT_EQ(one.meta_value("views_dropped"), "inside=26 too_close=5");
  std::vector<Instance> parts;
  const std::vector<std::string> names = {"p2", "p0", "p3", "p1"};
  for (std::size_t i : {2, 0, 3, 1}) {
    spec.shard = i;
    spec.shards = 4;
    parts.push_back(build_instance(spec));
    EXPECT_LT(parts.back().num_views(), one.num_views());
  }
  const Instance joined = join_shards(parts, names);
  EXPECT_EQ(joined.fingerprint(), one.fingerprint());
  EXPECT_EQ(vpb_bytes(joined), vpb_bytes(one));

  auto error_of = [&](std::vector<Instance> ps, std::vector<std::string> ns) {
    try {
      join_shards(std::move(ps), ns);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of({parts[0], parts[1], parts[2]}, {"p2", "p0", "p3"}).find("shard 1/4 is missing"),
            std::string::npos);
  EXPECT_NE(error_of({parts[0], parts[1], parts[2], parts[1]}, {"p2", "p0", "p3", "again"}).find("again"),
            std::string::npos);
  EXPECT_NE(error_of({parts[0], one}, {"p2", "whole"}).find("whole:meta shard: not a shard"), std::string::npos);
  spec.views = "sphere:201,radius=0.6";
  spec.shard = 1;
  EXPECT_NE(error_of({parts[0], parts[1], build_instance(spec), parts[2]}, {"p2", "p0", "other", "p3"}).find("other"),
            std::string::npos);
  EXPECT_THROW(parse_shard("4/4", "--shard"), InputError);
  EXPECT_THROW(parse_shard("1/0", "--shard"), InputError);
  EXPECT_THROW(parse_shard("-1/3", "--shard"), InputError);
  EXPECT_EQ(parse_shard("2/3", "--shard"), (std::pair<std::size_t, std::size_t>{2, 3}));
}

TEST(Views, GeneratorsAndViewFiles) {
  TriMesh knot = make_scene("knot", {0.5, 1});
  EXPECT_EQ(generate_views("sphere:50", knot).size(), 50u);
  auto hemi = generate_views("hemisphere:40", knot);
  ASSERT_EQ(hemi.size(), 40u);
  for (const auto& v : hemi) EXPECT_GE(v.position.z(), knot.bounds().centre().z());
  auto normals = generate_views("normals:30,standoff=0.5", knot);
  ASSERT_EQ(normals.size(), 30u);
  EXPECT_FALSE(generate_views("grid:spacing=2,height=0.5,yaw=4,pitch=0;20", knot).empty());
  auto dir = test::temp_dir();
  test::write_text(dir / "v.csv", "px,py,pz,dx,dy,dz\n0,0,5,0,0,-1\n1,0,5,0,0,-2,0,1,0,2\n");
  auto f = generate_views("file:" + (dir / "v.csv").string(), knot);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f[1].cost, 2.0);
  EXPECT_NEAR(f[1].direction.norm(), 1.0, 1e-12);
  test::write_text(dir / "v.json", R"({"views": [{"position": [0,0,5], "direction": [0,0,-1], "cost": 3}]})");
  EXPECT_DOUBLE_EQ(read_view_file((dir / "v.json").string())[0].cost, 3.0);
  test::write_text(dir / "zero.csv", "0,0,5,0,0,0\n");
  try {
    read_view_file((dir / "zero.csv").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("zero"), std::string::npos);
  }
  EXPECT_THROW(generate_views("cylinder:10", knot), InputError);
  EXPECT_THROW(generate_views("sphere:0", knot), InputError);
}

TEST(Camera, InvalidCamerasAreRejected) {
  EXPECT_THROW(camera(1, 0.5).validate("t"), InputError);
  Camera c = camera(0.1, 10);
  c.hfov_deg = 0;
  EXPECT_THROW(c.validate("t"), InputError);
  EXPECT_THROW(parse_camera("hfov=abc"), InputError);
  EXPECT_THROW(parse_camera("zoom=2"), InputError);
  Camera p = parse_camera("hfov=50,far=12");
  EXPECT_DOUBLE_EQ(p.hfov_deg, 50);
  EXPECT_DOUBLE_EQ(p.far, 12);
}

// A scene modelled with y up (most OBJ exports) needs hemisphere views above
// it in y: with up=y it is as coverable as the z-up original with the
// default generator, and the poses are the original's turned by the same
// rotation; with the default (z) up the hemisphere looks at its side.
TEST(Views, UpAxisTurnsTheGeneratorsWithTheScene) {
  const TriMesh z_up = make_scene("city", {0.5, 1});
  TriMesh y_up = z_up;
  const Eigen::Matrix3d turn = up_rotation("y", "test");
  for (auto& p : y_up.vertices) p = turn * p;
  Camera cam;
  resolve_camera_limits(cam, z_up.bounds());
  auto coverable = [&](const TriMesh& mesh, const std::string& spec) {
    const Instance inst = extract_instance(mesh, generate_views(spec, mesh), cam, {});
    return inst.coverable_weight() / inst.total_weight();
  };
  const double original = coverable(z_up, "hemisphere:60");
  const double turned = coverable(y_up, "hemisphere:60,up=y");
  const double sideways = coverable(y_up, "hemisphere:60");
  EXPECT_NEAR(turned, original, 1e-6);
  EXPECT_LT(sideways, original - 0.05) << "sideways " << sideways << " original " << original;
  const auto a = generate_views("grid:spacing=2,yaw=4", z_up), b = generate_views("grid:spacing=2,yaw=4,up=y", y_up);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((turn * a[i].position - b[i].position).norm(), 1e-9) << "grid view " << i;
    EXPECT_LT((turn * a[i].direction - b[i].direction).norm(), 1e-12) << "grid view " << i;
    EXPECT_LT((turn * a[i].up - b[i].up).norm(), 1e-12) << "grid view " << i;
  }
  EXPECT_EQ(with_up_axis("hemisphere:60", "y"), "hemisphere:60,up=y");
  EXPECT_EQ(with_up_axis("grid", "-x"), "grid:up=-x");
  EXPECT_EQ(up_axis_of("hemisphere:60,up=y"), "y");
  EXPECT_THROW(with_up_axis("file:views.csv", "y"), InputError);
  EXPECT_THROW(with_up_axis("hemisphere:60,up=x", "y"), InputError);
  EXPECT_THROW(generate_views("sphere:10,up=w", z_up), InputError);
}

// Kaba-style capture of a statue exported Y-up (as most OBJ files are): with
// --up y the hemisphere sees every face that faces up or sideways and that
// any view around the statue sees (sphere:300: not the plinth's underside,
// the contact faces or the insides) but for the nooks between the legs under
// the torso, seen only from below (0.3 % of the area); a Z-up hemisphere on
// the same file misses a part of them.
TEST(Views, AYUpStatueIsFullyCoveredByHemisphereViewsAboutY) {
  TriMesh statue = make_scene("statue", {});
  const Eigen::Matrix3d turn = up_rotation("y", "test");
  for (auto& p : statue.vertices) p = turn * p;
  const Vec3 up = turn * Vec3::UnitZ();
  Camera cam;
  resolve_camera_limits(cam, statue.bounds());
  const Instance around = extract_instance(statue, generate_views("sphere:300", statue), cam, {});
  const FaceGeometry g = face_geometry(statue);
  auto share_of_upper_faces = [&](const std::string& spec) {
    const Instance inst = extract_instance(statue, generate_views(spec, statue), cam, {});
    double want = 0, seen = 0;
    for (std::size_t f = 0; f < statue.num_faces(); ++f) {
      const FaceId id(static_cast<std::int32_t>(f));
      if (!around.coverable(id) || g.normal[f].dot(up) < -1e-9) continue;
      want += g.area[f];
      if (inst.coverable(id)) seen += g.area[f];
    }
    return seen / want;
  };
  const double about_y = share_of_upper_faces("hemisphere:300,up=y");
  const double about_z = share_of_upper_faces("hemisphere:300");
  EXPECT_GT(about_y, 0.995) << "about y " << about_y;
  EXPECT_LT(about_z, about_y - 0.05) << "about z " << about_z << ", about y " << about_y;
}

}  // namespace
}  // namespace vp
