// Triangle meshes: the first stage of the data flow (mesh -> views -> visibility
// -> instance). Per-face area, normal and centroid; unique edges with their
// adjacent faces, from which the lambda-greedy boundary length L(X) of Kaba
// eq. 3-4 is computed (an edge with 1 face is a mesh boundary, 2 interior,
// >2 non-manifold).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/ids.hpp"

namespace vp {

struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
  std::size_t num_faces() const { return triangles.size(); }
  Aabb bounds() const;
};

struct FaceGeometry {
  std::vector<double> area;
  std::vector<Vec3> normal;  // unit, right-handed from the vertex order
  std::vector<Vec3> centroid;
};
FaceGeometry face_geometry(const TriMesh& mesh);

// Unique undirected edges in CSR form: edge e joins vertices ends[e] and its
// adjacent faces are faces[offsets[e] .. offsets[e+1]).
struct MeshEdges {
  std::vector<std::array<std::int32_t, 2>> ends;
  std::vector<double> length;
  std::vector<std::int64_t> offsets{0};
  std::vector<FaceId> faces;
  std::size_t size() const { return length.size(); }
  std::size_t degree(std::size_t e) const { return static_cast<std::size_t>(offsets[e + 1] - offsets[e]); }
};
MeshEdges build_edges(const TriMesh& mesh);

struct MeshReport {
  std::size_t input_faces = 0;         // triangles after assimp's triangulation
  std::size_t degenerate_dropped = 0;  // zero-area or repeated-vertex triangles
  std::size_t welded_vertices = 0;     // duplicate positions joined
  std::size_t boundary_edges = 0;
  std::size_t interior_edges = 0;
  std::size_t nonmanifold_edges = 0;
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
};

// Joins identical vertex positions, drops degenerate faces and unused vertices,
// validates indices and coordinates (InputError naming `source`), and fills
// the edge counts of `report`.
void clean_mesh(TriMesh& mesh, MeshReport& report, const std::string& source);

// Any format assimp reads; triangulated and cleaned. Throws InputError for an
// unreadable file, no triangles, or non-finite coordinates.
TriMesh load_mesh(const std::string& path, MeshReport* report = nullptr);
// Checks a file before assimp reads it (exists, not a folder, no PLY header
// assimp would hang on); InputError otherwise.
void precheck_for_assimp(const std::string& path);

// Writes .ply (binary little-endian, or ASCII with ascii=true), .obj, .off or
// .stl (ASCII), chosen by the extension; atomically. "-": PLY on standard
// output.
void write_mesh(const TriMesh& mesh, const std::string& path, bool ascii = false);

}  // namespace vp
