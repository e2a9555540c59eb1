// Mesh files: reading through assimp (every format it supports), writing the
// few simple formats vpbench emits itself.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "mesh/mesh.hpp"

namespace vp {

namespace fs = std::filesystem;

// assimp is not ours: everything it returns is validated here (indices,
// finiteness, counts) before the rest of vpbench sees it.
static constexpr std::size_t kMaxFaces = 200'000'000;

void precheck_for_assimp(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a directory, expected a mesh file");
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  // assimp 5.2's PLY reader never returns on a header without end_header
  // (found by the exploration tests): refuse such files before it sees them.
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.rfind("ply", 0) == 0 && head.find("end_header") == std::string::npos)
    throw InputError(path, "header", "a PLY header without end_header (truncated file?)");
}

TriMesh load_mesh(const std::string& path, MeshReport* report) {
  precheck_for_assimp(path);
  Assimp::Importer importer;
  // Points and lines are not surfaces: let assimp drop them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType);
  if (!scene) throw InputError(path, "", fmt::format("cannot read mesh: {}", importer.GetErrorString()));
  TriMesh mesh;
  std::size_t total = 0;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* am = scene->mMeshes[mi];
    if (!am || !(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    total += am->mNumFaces;
    if (total > kMaxFaces) throw InputError(path, "", fmt::format("more than {} faces", kMaxFaces));
    const auto base = static_cast<std::int64_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<std::int32_t, 3> t{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= am->mNumVertices)
          throw InputError(path, fmt::format("mesh {} face {}", mi, f), "vertex index out of range");
        t[k] = static_cast<std::int32_t>(base + face.mIndices[k]);
      }
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty()) throw InputError(path, "", "file contains no triangles");
  MeshReport local;
  clean_mesh(mesh, report ? *report : local, path);
  return mesh;
}

static void write_ply(const TriMesh& m, std::ostream& out, bool ascii) {
  fmt::print(out, "ply\nformat {} 1.0\ncomment written by vpbench\n", ascii ? "ascii" : "binary_little_endian");
  fmt::print(out, "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n", m.vertices.size());
  fmt::print(out, "element face {}\nproperty list uchar int vertex_indices\nend_header\n", m.triangles.size());
  if (ascii) {
    for (const auto& v : m.vertices) fmt::print(out, "{} {} {}\n", v.x(), v.y(), v.z());
    for (const auto& t : m.triangles) fmt::print(out, "3 {} {} {}\n", t[0], t[1], t[2]);
    return;
  }
  for (const auto& v : m.vertices) {
    float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
  }
  for (const auto& t : m.triangles) {
    unsigned char n = 3;
    out.write(reinterpret_cast<const char*>(&n), 1);
    out.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(std::int32_t));
  }
}

void write_mesh(const TriMesh& m, const std::string& path, bool ascii) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply" && ext != ".obj" && ext != ".off" && ext != ".stl")
    throw InputError(path, "", "unsupported mesh extension for writing (use .ply, .obj, .off or .stl)");
  write_file_atomic(path, [&](std::ostream& out) {
    if (ext == ".ply") {
      write_ply(m, out, ascii);
    } else if (ext == ".obj") {
      fmt::print(out, "# written by vpbench\n");
      for (const auto& v : m.vertices) fmt::print(out, "v {} {} {}\n", v.x(), v.y(), v.z());
      for (const auto& t : m.triangles) fmt::print(out, "f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    } else if (ext == ".off") {
      fmt::print(out, "OFF\n{} {} 0\n", m.vertices.size(), m.triangles.size());
      for (const auto& v : m.vertices) fmt::print(out, "{} {} {}\n", v.x(), v.y(), v.z());
      for (const auto& t : m.triangles) fmt::print(out, "3 {} {} {}\n", t[0], t[1], t[2]);
    } else {
      fmt::print(out, "solid vpbench\n");
      FaceGeometry g = face_geometry(m);
      for (std::size_t f = 0; f < m.triangles.size(); ++f) {
        const Vec3& n = g.normal[f];
        fmt::print(out, "facet normal {} {} {}\n outer loop\n", n.x(), n.y(), n.z());
        for (auto i : m.triangles[f]) {
          const Vec3& v = m.vertices[i];
          fmt::print(out, "  vertex {} {} {}\n", v.x(), v.y(), v.z());
        }
        fmt::print(out, " endloop\nendfacet\n");
      }
      fmt::print(out, "endsolid vpbench\n");
    }
  });
}

}  // namespace vp
