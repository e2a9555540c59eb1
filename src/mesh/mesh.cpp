#include "mesh/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"

namespace vp {

Aabb TriMesh::bounds() const {
  Aabb b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

FaceGeometry face_geometry(const TriMesh& mesh) {
  FaceGeometry g;
  const std::size_t m = mesh.num_faces();
  g.area.resize(m);
  g.normal.resize(m);
  g.centroid.resize(m);
  for (std::size_t f = 0; f < m; ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    Vec3 n = (b - a).cross(c - a);
    double len = n.norm();
    g.area[f] = 0.5 * len;
    g.normal[f] = len > 0 ? Vec3(n / len) : Vec3(0, 0, 1);
    g.centroid[f] = (a + b + c) / 3.0;
  }
  return g;
}

MeshEdges build_edges(const TriMesh& mesh) {
  // Sort (min vertex, max vertex, face) triples: deterministic edge order
  // independent of hashing, and CSR adjacency in one pass.
  struct Half {
    std::int32_t a, b;
    std::int32_t face;
  };
  std::vector<Half> halves;
  halves.reserve(mesh.num_faces() * 3);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      std::int32_t u = t[k], v = t[(k + 1) % 3];
      halves.push_back({std::min(u, v), std::max(u, v), static_cast<std::int32_t>(f)});
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    if (x.a != y.a) return x.a < y.a;
    if (x.b != y.b) return x.b < y.b;
    return x.face < y.face;
  });
  MeshEdges e;
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].a == halves[i].a && halves[j].b == halves[i].b) {
      // A face touching the same edge twice is impossible after cleaning.
      e.faces.push_back(FaceId(halves[j].face));
      ++j;
    }
    e.ends.push_back({halves[i].a, halves[i].b});
    e.length.push_back((mesh.vertices[halves[i].a] - mesh.vertices[halves[i].b]).norm());
    e.offsets.push_back(static_cast<std::int64_t>(e.faces.size()));
    i = j;
  }
  return e;
}

namespace {
struct Vec3Hash {
  std::size_t operator()(const Vec3& v) const noexcept {
    std::size_t h = 0;
    for (int i = 0; i < 3; ++i) {
      double x = v[i] == 0.0 ? 0.0 : v[i];
      h = h * 1000003u ^ std::hash<double>{}(x);
    }
    return h;
  }
};
}  // namespace

void clean_mesh(TriMesh& mesh, MeshReport& report, const std::string& source) {
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t i = 0; i < nv; ++i)
    if (!mesh.vertices[i].allFinite())
      throw InputError(source, fmt::format("vertex {}", i), "coordinate is NaN or infinite");
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (auto idx : mesh.triangles[f])
      if (idx < 0 || static_cast<std::size_t>(idx) >= nv)
        throw InputError(source, fmt::format("face {}", f),
                         fmt::format("vertex index {} out of range [0, {})", idx, nv));
  report.input_faces = mesh.triangles.size();

  // Join identical positions so that edges shared by faces of different
  // sub-meshes (or of formats that repeat vertices per face, like STL) connect.
  std::unordered_map<Vec3, std::int32_t, Vec3Hash> index;
  index.reserve(nv * 2);
  std::vector<std::int32_t> remap(nv);
  std::vector<Vec3> verts;
  verts.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    auto [it, inserted] = index.try_emplace(mesh.vertices[i], static_cast<std::int32_t>(verts.size()));
    if (inserted) verts.push_back(mesh.vertices[i]);
    remap[i] = it->second;
  }
  report.welded_vertices = nv - verts.size();

  // Degenerate: repeated vertex, or area below a tolerance relative to the
  // scene size (zero up to rounding).
  Aabb box;
  for (const auto& v : verts) box.extend(v);
  const double diag = verts.empty() ? 0.0 : box.diagonal();
  const double min_double_area = 1e-14 * diag * diag;
  std::vector<std::array<std::int32_t, 3>> tris;
  tris.reserve(mesh.triangles.size());
  for (auto t : mesh.triangles) {
    for (auto& i : t) i = remap[i];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    Vec3 n = (verts[t[1]] - verts[t[0]]).cross(verts[t[2]] - verts[t[0]]);
    if (!(n.norm() > min_double_area)) continue;
    tris.push_back(t);
  }
  report.degenerate_dropped = mesh.triangles.size() - tris.size();
  if (tris.empty()) throw InputError(source, "", "mesh has no (non-degenerate) triangles");

  // Drop unused vertices, keeping first-use order for determinism.
  std::vector<std::int32_t> used(verts.size(), -1);
  std::vector<Vec3> compact;
  for (auto& t : tris)
    for (auto& i : t) {
      if (used[i] < 0) {
        used[i] = static_cast<std::int32_t>(compact.size());
        compact.push_back(verts[i]);
      }
      i = used[i];
    }
  mesh.vertices = std::move(compact);
  mesh.triangles = std::move(tris);

  MeshEdges edges = build_edges(mesh);
  report.boundary_edges = report.interior_edges = report.nonmanifold_edges = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    auto d = edges.degree(e);
    if (d == 1)
      ++report.boundary_edges;
    else if (d == 2)
      ++report.interior_edges;
    else
      ++report.nonmanifold_edges;
  }
}

}  // namespace vp
