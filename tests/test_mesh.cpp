#include <gtest/gtest.h>

#include "core/error.hpp"
#include "mesh/mesh.hpp"
#include "mesh/scenes.hpp"
#include "test_util.hpp"

namespace vp {
namespace {

TEST(Mesh, EveryWrittenFormatLoadsBackThroughAssimp) {
  auto dir = test::temp_dir();
  TriMesh cube = make_scene("cube", {0.0625, 1});  // one cell a side: 12 triangles
  ASSERT_EQ(cube.num_faces(), 12u);
  for (const char* name : {"c.ply", "c_ascii.ply", "c.obj", "c.off", "c.stl"}) {
    auto path = (dir / name).string();
    write_mesh(cube, path, std::string(name).find("ascii") != std::string::npos);
    MeshReport r;
    TriMesh back = load_mesh(path, &r);
    EXPECT_EQ(back.num_faces(), 12u) << name;
    EXPECT_EQ(back.vertices.size(), 8u) << name << ": identical vertices must be joined";
    EXPECT_TRUE(r.closed()) << name;
    EXPECT_EQ(r.interior_edges, 18u) << name;
  }
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
  }
  if (i < in.size()) {
    unsigned v = (unsigned char)in[i] << 16 | (i + 1 < in.size() ? (unsigned char)in[i + 1] << 8 : 0);
    out += t[(v >> 18) & 63];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

TEST(Mesh, GltfLoadsThroughAssimp) {
  // Two triangles (a unit square) in a glTF 2.0 file with an embedded buffer.
  auto dir = test::temp_dir();
  float pos[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  std::string buf(reinterpret_cast<const char*>(pos), sizeof pos);
  buf.append(reinterpret_cast<const char*>(idx), sizeof idx);
  std::string gltf = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": 60, "uri": "data:application/octet-stream;base64,)" +
                     base64(buf) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
                  {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
  test::write_text(dir / "square.gltf", gltf);
  MeshReport r;
  TriMesh m = load_mesh((dir / "square.gltf").string(), &r);
  EXPECT_EQ(m.num_faces(), 2u);
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.interior_edges, 1u);
}

TEST(Mesh, DegenerateFacesAreDroppedAndCounted) {
  auto dir = test::temp_dir();
  test::write_text(dir / "d.obj",
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                   "f 1 2 3\n"    // fine
                   "f 1 2 4\n"    // collinear: zero area
                   "f 1 1 3\n");  // repeated vertex
  MeshReport r;
  TriMesh m = load_mesh((dir / "d.obj").string(), &r);
  EXPECT_EQ(m.num_faces(), 1u);
  EXPECT_EQ(r.degenerate_dropped, 2u);
}

TEST(Mesh, NanCoordinatesAreRejectedNamingTheFile) {
  auto dir = test::temp_dir();
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {std::nan(""), 1, 0}};
  m.triangles = {{0, 1, 2}};
  MeshReport r;
  try {
    clean_mesh(m, r, "bad.obj");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
}

TEST(Mesh, UnreadableAndEmptyFilesGiveClearErrors) {
  auto dir = test::temp_dir();
  EXPECT_THROW(load_mesh((dir / "missing.ply").string()), InputError);
  test::write_text(dir / "empty.obj", "");
  EXPECT_THROW(load_mesh((dir / "empty.obj").string()), InputError);
  test::write_text(dir / "garbage.ply", "ply\nformat nonsense\n");
  EXPECT_THROW(load_mesh((dir / "garbage.ply").string()), InputError);
  EXPECT_THROW(load_mesh(dir.string()), InputError);
}

TEST(Mesh, BoundaryInteriorAndNonManifoldEdgesOnHandBuiltMeshes) {
  auto count = [](TriMesh m) {
    MeshReport r;
    clean_mesh(m, r, "hand");
    return r;
  };
  TriMesh one;
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  auto r1 = count(one);
  EXPECT_EQ(r1.boundary_edges, 3u);
  EXPECT_EQ(r1.interior_edges, 0u);

  TriMesh two = one;
  two.vertices.push_back({1, 1, 0});
  two.triangles.push_back({1, 3, 2});
  auto r2 = count(two);
  EXPECT_EQ(r2.boundary_edges, 4u);
  EXPECT_EQ(r2.interior_edges, 1u);

  TriMesh fin = two;  // a third triangle on edge 1-2: non-manifold
  fin.vertices.push_back({0.5, 0.5, 1});
  fin.triangles.push_back({1, 2, 4});
  auto r3 = count(fin);
  EXPECT_EQ(r3.nonmanifold_edges, 1u);
  EXPECT_EQ(r3.boundary_edges, 6u);

  MeshEdges e = build_edges(fin);
  std::size_t three = 0;
  for (std::size_t k = 0; k < e.size(); ++k) three += e.degree(k) == 3;
  EXPECT_EQ(three, 1u);
}

TEST(Mesh, FaceGeometryAreasNormalsCentroids) {
  TriMesh t;
  t.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  t.triangles = {{0, 1, 2}};
  FaceGeometry g = face_geometry(t);
  EXPECT_DOUBLE_EQ(g.area[0], 2.0);
  EXPECT_NEAR(g.normal[0].z(), 1.0, 1e-12);
  EXPECT_NEAR(g.centroid[0].x(), 2.0 / 3, 1e-12);
}

TEST(Scenes, DeterministicClosedWhereSolidAndSizedLikeThePaper) {
  for (const auto& s : scene_catalogue()) {
    TriMesh a = make_scene(s.name), b = make_scene(s.name);
    ASSERT_EQ(a.num_faces(), b.num_faces()) << s.name;
    EXPECT_EQ(a.vertices, b.vertices) << s.name;
    EXPECT_GE(a.num_faces(), 3000u) << s.name;
    EXPECT_LE(a.num_faces(), 120000u) << s.name;
  }
  for (const char* solid : {"knot", "cube", "sphere"}) {
    MeshReport r;
    TriMesh m = make_scene(solid);
    clean_mesh(m, r, solid);
    EXPECT_TRUE(r.closed()) << solid << ": " << r.boundary_edges << " boundary, " << r.nonmanifold_edges
                            << " non-manifold";
  }
  EXPECT_GT(make_scene("knot", {2.0, 1}).num_faces(), 3 * make_scene("knot").num_faces());
  EXPECT_THROW(make_scene("teapot"), InputError);
  EXPECT_THROW(make_scene("knot", {0.0, 1}), InputError);
}

TEST(Scenes, ClosedScenesHaveOutwardNormals) {
  // Signed volume > 0 iff normals point outward.
  for (const char* name : {"knot", "cube", "sphere"}) {
    TriMesh m = make_scene(name);
    double vol = 0;
    for (const auto& t : m.triangles) vol += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
    EXPECT_GT(vol, 0) << name;
  }
}

}  // namespace
}  // namespace vp
