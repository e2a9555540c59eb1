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
#include <functional>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/process.hpp"
#include "mesh/mesh.hpp"

namespace vp {

namespace fs = std::filesystem;

// assimp is not ours: everything it returns is validated here (indices,
// finiteness, counts) before the rest of vpbench sees it.
static constexpr std::size_t kMaxFaces = 200'000'000;

namespace {
// A binary PLY must hold at least what its header declares: fixed-size
// properties, and for list properties their count plus, for faces, three
// indices. A shorter file is truncated; assimp would read past its end.
void check_binary_ply_size(const std::string& path, const std::string& head, std::uint64_t size) {
  if (head.find("format binary") == std::string::npos) return;
  const std::size_t end = head.find("end_header");
  const std::size_t data_at = head.find('\n', end) + 1;
  auto type_size = [](const std::string& t) -> std::uint64_t {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  std::istringstream lines(head.substr(0, end));
  std::string line, element;
  std::uint64_t count = 0, need = 0, per = 0;
  auto close_element = [&] { need += count * per; };
  while (std::getline(lines, line)) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (key == "element") {
      close_element();
      per = 0;
      w >> element >> count;
    } else if (key == "property") {
      std::string t;
      w >> t;
      if (t == "list") {
        std::string ct, it;
        w >> ct >> it;
        per += type_size(ct) + (element == "face" ? 3 * type_size(it) : 0);
      } else {
        per += type_size(t);
      }
    }
  }
  close_element();
  if (size < data_at + need)
    throw InputError(path, "header",
                     fmt::format("the header declares at least {} bytes of data, the file holds {}: truncated", need,
                                 size > data_at ? size - data_at : 0));
}

// A binary STL (not starting with "solid") is 84 bytes and 50 a triangle.
void check_binary_stl_size(const std::string& path, const std::string& head, std::uint64_t size) {
  if (fs::path(path).extension() != ".stl" && fs::path(path).extension() != ".STL") return;
  if (head.rfind("solid", 0) == 0 || head.size() < 84) return;
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);
  if (size < 84 + 50 * static_cast<std::uint64_t>(n))
    throw InputError(path, "header",
                     fmt::format("the header declares {} triangles ({} bytes), the file holds {}: truncated", n,
                                 84 + 50 * static_cast<std::uint64_t>(n), size));
}
}  // namespace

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
  const auto size = static_cast<std::uint64_t>(fs::file_size(path, ec));
  if (head.rfind("ply", 0) == 0)
    check_binary_ply_size(path, head, size);
  else
    check_binary_stl_size(path, head, size);
}

namespace {
// assimp's part of reading a mesh: the triangles of every mesh in the file,
// validated (indices in range, counts bounded), before cleaning.
TriMesh import_with_assimp(const std::string& path) {
  Assimp::Importer importer;
  // Points and lines are not surfaces: let assimp drop them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_SortByPType);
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
  return mesh;
}

// The child's answer on the pipe: 'M', the counts, vertices and triangles;
// or 'E', then the position and the reason of its InputError.
using Write = WriteFn;
void send_text(const Write& write, const std::string& s) {
  const std::uint64_t n = s.size();
  write(&n, sizeof n);
  write(s.data(), s.size());
}

void send_mesh(const Write& write, const std::string& path) {
  try {
    const TriMesh m = import_with_assimp(path);
    const std::uint64_t counts[2] = {m.vertices.size(), m.triangles.size()};
    write("M", 1);
    write(counts, sizeof counts);
    write(m.vertices.data(), m.vertices.size() * sizeof(Vec3));
    write(m.triangles.data(), m.triangles.size() * sizeof(m.triangles[0]));
  } catch (const InputError& e) {
    write("E", 1);
    send_text(write, e.position());
    send_text(write, e.reason());
  }
}

// Reads what send_mesh wrote; `bytes` was checked to hold it.
class Reader {
 public:
  explicit Reader(const std::string& bytes) : b_(bytes) {}
  bool take(void* out, std::size_t n) {
    if (b_.size() - at_ < n) return false;
    std::memcpy(out, b_.data() + at_, n);
    at_ += n;
    return true;
  }
  bool text(std::string& out) {
    std::uint64_t n = 0;
    if (!take(&n, sizeof n) || b_.size() - at_ < n) return false;
    out.assign(b_.data() + at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return true;
  }

 private:
  const std::string& b_;
  std::size_t at_ = 0;
};
}  // namespace

// assimp runs in a child process (core/process.hpp): a malformed file that
// crashes it (a cut binary PLY, a deeply nested glTF) is exit 2 naming the
// file, never a crash of vpbench.
TriMesh load_mesh(const std::string& path, MeshReport* report) {
  precheck_for_assimp(path);
  const IsolatedResult child = run_isolated([&](const Write& write) { send_mesh(write, path); });
  if (!child.finished)
    throw InputError(path, "",
                     child.signal ? fmt::format("the mesh reader (assimp) crashed on this file (signal {}): "
                                                "it is malformed or truncated",
                                                child.signal)
                                  : "the mesh reader (assimp) failed on this file");
  Reader in(child.output);
  char tag = 0;
  std::string position, reason;
  if (!in.take(&tag, 1)) throw InputError(path, "", "the mesh reader (assimp) returned nothing");
  if (tag == 'E') {
    if (!in.text(position) || !in.text(reason)) throw InputError(path, "", "cannot read mesh");
    throw InputError(path, position, reason);
  }
  std::uint64_t counts[2] = {0, 0};
  TriMesh mesh;
  if (!in.take(counts, sizeof counts) || counts[0] > kMaxFaces * 3 || counts[1] > kMaxFaces)
    throw InputError(path, "", "the mesh reader (assimp) returned a malformed answer");
  mesh.vertices.resize(static_cast<std::size_t>(counts[0]));
  mesh.triangles.resize(static_cast<std::size_t>(counts[1]));
  if (!in.take(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3)) ||
      !in.take(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0])))
    throw InputError(path, "", "the mesh reader (assimp) returned a truncated answer");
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
  std::string ext = path == "-" ? ".ply" : fs::path(path).extension().string();  // "-": PLY on standard output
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
