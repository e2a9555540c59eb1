#include "mesh/scenes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <numbers>

#include "core/error.hpp"

namespace vp {

namespace {

constexpr double kPi = std::numbers::pi;

// A 64-bit mixer (splitmix64) so that procedural noise is identical on every
// platform (std distributions are not specified bit-exactly).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double unit(std::uint64_t x) { return static_cast<double>(mix(x) >> 11) * 0x1.0p-53; }

int scaled(int base, double detail, int minimum = 1) {
  return std::max(minimum, static_cast<int>(std::lround(base * detail)));
}

struct Builder {
  TriMesh mesh;
  std::int32_t vertex(const Vec3& p) {
    mesh.vertices.push_back(p);
    return static_cast<std::int32_t>(mesh.vertices.size() - 1);
  }
  void tri(std::int32_t a, std::int32_t b, std::int32_t c) { mesh.triangles.push_back({a, b, c}); }
  // Quad a-b-c-d counter-clockwise seen from outside.
  void quad(std::int32_t a, std::int32_t b, std::int32_t c, std::int32_t d) {
    tri(a, b, c);
    tri(a, c, d);
  }

  // Axis-aligned box subdivided into cells of about `cell` size, outward
  // normals. Vertices are computed per lattice index from one formula per axis
  // so that the six sides share bit-identical corners (watertight after welding).
  void box(const Vec3& lo, const Vec3& hi, double cell) {
    int n[3];
    for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell - 1e-9)));
    auto coord = [&](int a, int i) { return i == n[a] ? hi[a] : lo[a] + (hi[a] - lo[a]) * i / n[a]; };
    for (int a = 0; a < 3; ++a) {
      int u = (a + 1) % 3, v = (a + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        std::vector<std::int32_t> ids((n[u] + 1) * (n[v] + 1));
        for (int j = 0; j <= n[v]; ++j)
          for (int i = 0; i <= n[u]; ++i) {
            Vec3 p;
            p[a] = side ? hi[a] : lo[a];
            p[u] = coord(u, i);
            p[v] = coord(v, j);
            ids[j * (n[u] + 1) + i] = vertex(p);
          }
        for (int j = 0; j < n[v]; ++j)
          for (int i = 0; i < n[u]; ++i) {
            auto a0 = ids[j * (n[u] + 1) + i], a1 = ids[j * (n[u] + 1) + i + 1];
            auto b0 = ids[(j + 1) * (n[u] + 1) + i], b1 = ids[(j + 1) * (n[u] + 1) + i + 1];
            // e_u x e_v = +e_a: counter-clockwise for the +a side.
            if (side)
              quad(a0, a1, b1, b0);
            else
              quad(a0, b0, b1, a1);
          }
      }
    }
  }

  // A closed tube along a closed curve, with parallel-transported frames.
  void tube(const std::vector<Vec3>& curve, double radius, int sides) {
    const int n = static_cast<int>(curve.size());
    std::vector<Vec3> tangent(n);
    for (int i = 0; i < n; ++i) tangent[i] = (curve[(i + 1) % n] - curve[(i + n - 1) % n]).normalized();
    Vec3 normal = tangent[0].unitOrthogonal();
    std::vector<Vec3> normals(n);
    for (int i = 0; i < n; ++i) {
      normal = (normal - normal.dot(tangent[i]) * tangent[i]).normalized();
      normals[i] = normal;
    }
    // Spread the closure twist of the transported frame evenly along the curve.
    Vec3 end = (normals[n - 1] - normals[n - 1].dot(tangent[0]) * tangent[0]).normalized();
    double twist = std::atan2(tangent[0].dot(end.cross(normals[0])), end.dot(normals[0]));
    int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i < n; ++i) {
      double extra = twist * i / n;
      Vec3 nn = Eigen::AngleAxisd(extra, tangent[i]) * normals[i];
      Vec3 bb = tangent[i].cross(nn);
      for (int s = 0; s < sides; ++s) {
        double a = 2 * kPi * s / sides;
        vertex(curve[i] + radius * (std::cos(a) * nn + std::sin(a) * bb));
      }
    }
    // Winding: around the tube first, then along it, so normals point outward.
    for (int i = 0; i < n; ++i)
      for (int s = 0; s < sides; ++s) {
        int i1 = (i + 1) % n, s1 = (s + 1) % sides;
        quad(base + i * sides + s, base + i * sides + s1, base + i1 * sides + s1, base + i1 * sides + s);
      }
  }

  // Closed (tapered) cylinder along z from z0 to z1 with end caps.
  void cylinder(const Vec3& base_centre, double r0, double r1, double height, int segments, int rings) {
    std::vector<std::int32_t> ring_ids;
    for (int k = 0; k <= rings; ++k) {
      double t = static_cast<double>(k) / rings;
      double r = r0 + (r1 - r0) * t;
      for (int s = 0; s < segments; ++s) {
        double a = 2 * kPi * s / segments;
        ring_ids.push_back(vertex(base_centre + Vec3(r * std::cos(a), r * std::sin(a), height * t)));
      }
    }
    for (int k = 0; k < rings; ++k)
      for (int s = 0; s < segments; ++s) {
        int s1 = (s + 1) % segments;
        quad(ring_ids[k * segments + s], ring_ids[k * segments + s1], ring_ids[(k + 1) * segments + s1],
             ring_ids[(k + 1) * segments + s]);
      }
    auto bottom = vertex(base_centre);
    auto top = vertex(base_centre + Vec3(0, 0, height));
    for (int s = 0; s < segments; ++s) {
      int s1 = (s + 1) % segments;
      tri(bottom, ring_ids[s1], ring_ids[s]);
      tri(top, ring_ids[rings * segments + s], ring_ids[rings * segments + s1]);
    }
  }

  // Icosphere: subdivided icosahedron, exactly shared midpoints (watertight).
  void icosphere(const Vec3& centre, double radius, int levels) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p.normalize();
    std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
      std::map<std::pair<int, int>, int> mid;
      auto midpoint = [&](int a, int b) {
        auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        v.push_back((v[a] + v[b]).normalized());
        int id = static_cast<int>(v.size() - 1);
        mid.emplace(key, id);
        return id;
      };
      std::vector<std::array<int, 3>> g;
      for (auto [a, b, c] : f) {
        int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        g.push_back({a, ab, ca});
        g.push_back({b, bc, ab});
        g.push_back({c, ca, bc});
        g.push_back({ab, bc, ca});
      }
      f = std::move(g);
    }
    int base = static_cast<int>(mesh.vertices.size());
    for (const auto& p : v) vertex(centre + radius * p);
    for (auto [a, b, c] : f) tri(base + a, base + b, base + c);
  }
};

// (2,3) torus knot, the paper's "Knot" toy object.
TriMesh knot(const SceneParams& p) {
  Builder b;
  const int segments = scaled(400, p.detail, 24), sides = scaled(32, p.detail, 6);
  std::vector<Vec3> curve;
  for (int i = 0; i < segments; ++i) {
    double t = 2 * kPi * i / segments;
    double r = 2.0 + std::cos(3 * t);
    curve.emplace_back(r * std::cos(2 * t), r * std::sin(2 * t), -std::sin(3 * t));
  }
  b.tube(curve, 0.45, sides);
  return b.mesh;
}

// Fractal heightfield ("Mountains"): fBm of value noise, 100 x 100 units.
TriMesh terrain(const SceneParams& p) {
  Builder b;
  const int n = scaled(128, p.detail, 4);
  const double size = 100.0;
  auto lattice = [&](int octave, int i, int j) {
    return unit(p.seed * 0x100000001b3ULL ^ (static_cast<std::uint64_t>(octave) << 48) ^
                (static_cast<std::uint64_t>(i & 0xffffff) << 24) ^ static_cast<std::uint64_t>(j & 0xffffff));
  };
  auto noise = [&](int octave, double x, double y) {
    int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    double fx = x - i, fy = y - j;
    fx = fx * fx * (3 - 2 * fx);
    fy = fy * fy * (3 - 2 * fy);
    double a = lattice(octave, i, j), bb = lattice(octave, i + 1, j);
    double c = lattice(octave, i, j + 1), d = lattice(octave, i + 1, j + 1);
    return (a * (1 - fx) + bb * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
  };
  auto height = [&](double x, double y) {
    double h = 0, amp = 1, freq = 3.0 / size;
    for (int o = 0; o < 6; ++o) {
      h += amp * noise(o, x * freq, y * freq);
      amp *= 0.5;
      freq *= 2.0;
    }
    return 18.0 * h;
  };
  std::vector<std::int32_t> id((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = size * i / n, y = size * j / n;
      id[j * (n + 1) + i] = b.vertex(Vec3(x, y, height(x, y)));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      b.quad(id[j * (n + 1) + i], id[j * (n + 1) + i + 1], id[(j + 1) * (n + 1) + i + 1], id[(j + 1) * (n + 1) + i]);
  return b.mesh;
}

// Blocks of buildings on a ground plane: the mobile-coverage scene (Tamassia
// §V uses city-scale SfM reconstructions). 200 x 200 units, streets of 12.
TriMesh city(const SceneParams& p) {
  Builder b;
  const double size = 200.0, block = 40.0, street = 12.0;
  const double cell = 4.0 / p.detail;
  // Ground: a subdivided plane facing up, slightly below the building bases so
  // that ground and walls do not share coplanar overlapping faces.
  const int g = scaled(50, p.detail, 2);
  std::vector<std::int32_t> id((g + 1) * (g + 1));
  for (int j = 0; j <= g; ++j)
    for (int i = 0; i <= g; ++i) id[j * (g + 1) + i] = b.vertex(Vec3(size * i / g, size * j / g, 0.0));
  for (int j = 0; j < g; ++j)
    for (int i = 0; i < g; ++i)
      b.quad(id[j * (g + 1) + i], id[j * (g + 1) + i + 1], id[(j + 1) * (g + 1) + i + 1], id[(j + 1) * (g + 1) + i]);
  int k = 0;
  for (double x0 = street; x0 + block <= size; x0 += block + street)
    for (double y0 = street; y0 + block <= size; y0 += block + street) {
      // Each block holds 1-4 buildings of random footprint and height.
      int count = 1 + static_cast<int>(unit(p.seed * 7919 + k) * 4);
      for (int q = 0; q < count; ++q, ++k) {
        double w = block / 2 - 2;
        double ox = (q % 2) * block / 2, oy = (q / 2) * block / 2;
        if (count == 1) w = block - 4, ox = oy = 0;
        double h = 8 + 40 * unit(p.seed * 104729 + k * 31 + 5);
        Vec3 lo(x0 + ox + 1, y0 + oy + 1, 0.05), hi(x0 + ox + 1 + w, y0 + oy + 1 + w, 0.05 + h);
        b.box(lo, hi, cell);
      }
    }
  return b.mesh;
}

// Wind turbine: tapered tower, nacelle, hub and three blades.
TriMesh turbine(const SceneParams& p) {
  Builder b;
  const int seg = scaled(48, p.detail, 8);
  b.cylinder(Vec3(0, 0, 0), 2.0, 1.2, 60.0, seg, scaled(40, p.detail, 2));
  b.box(Vec3(-2.0, -6.0, 60.0), Vec3(2.0, 4.0, 64.0), 0.5 / p.detail);
  b.icosphere(Vec3(0, -6.8, 62.0), 1.6, p.detail >= 1.5 ? 4 : 3);
  const int along = scaled(60, p.detail, 4), around = scaled(16, p.detail, 4);
  for (int blade = 0; blade < 3; ++blade) {
    double phi = 2 * kPi * blade / 3 + kPi / 2;
    Vec3 dir(std::cos(phi), 0, std::sin(phi));
    Vec3 side = Vec3(0, 1, 0).cross(dir).normalized();
    std::vector<std::vector<std::int32_t>> rings;
    for (int i = 0; i <= along; ++i) {
      double s = static_cast<double>(i) / along;
      double chord = 2.2 * (1 - 0.8 * s), thick = 0.5 * (1 - 0.7 * s);
      double pitch = 0.5 * (1 - s);  // blade twist
      Vec3 c = Vec3(0, -7.2, 62.0) + dir * (1.2 + 30.0 * s);
      Vec3 u = std::cos(pitch) * side + std::sin(pitch) * Vec3(0, 1, 0);
      Vec3 w = dir.cross(u).normalized();
      std::vector<std::int32_t> ring;
      for (int a = 0; a < around; ++a) {
        double t = 2 * kPi * a / around;
        ring.push_back(b.vertex(c + 0.5 * chord * std::cos(t) * u + 0.5 * thick * std::sin(t) * w));
      }
      rings.push_back(ring);
    }
    for (int i = 0; i < along; ++i)
      for (int a = 0; a < around; ++a) {
        int a1 = (a + 1) % around;
        b.quad(rings[i][a], rings[i][a1], rings[i + 1][a1], rings[i + 1][a]);
      }
    auto root = b.vertex(Vec3(0, -7.2, 62.0) + dir * 1.2), tip = b.vertex(Vec3(0, -7.2, 62.0) + dir * 31.2);
    for (int a = 0; a < around; ++a) {
      int a1 = (a + 1) % around;
      b.tri(root, rings[0][a1], rings[0][a]);
      b.tri(tip, rings[along][a], rings[along][a1]);
    }
  }
  return b.mesh;
}

// A figure on a plinth, the usual subject of a statue capture: legs, torso,
// hanging arms clear of the torso, a head. Z-up like every embedded scene;
// `vpbench scene statue --up y` writes it as most OBJ exports are (Y-up).
TriMesh statue(const SceneParams& p) {
  Builder b;
  b.box(Vec3(-1.2, -1.2, 0.0), Vec3(1.2, 1.2, 1.0), 0.1 / p.detail);
  const int seg = scaled(32, p.detail, 8), rings = scaled(16, p.detail, 2);
  for (double x : {-0.3, 0.3}) b.cylinder(Vec3(x, 0, 1.0), 0.2, 0.16, 1.6, seg, rings);
  b.cylinder(Vec3(0, 0, 2.6), 0.55, 0.45, 1.4, scaled(48, p.detail, 8), scaled(20, p.detail, 2));
  for (double x : {-0.8, 0.8}) b.cylinder(Vec3(x, 0, 2.5), 0.13, 0.11, 1.45, scaled(24, p.detail, 8), rings);
  b.icosphere(Vec3(0, 0, 4.3), 0.32, p.detail >= 1.5 ? 4 : 3);
  return b.mesh;
}

// Unit-ish cube [-1, 1]^3; detail 1 gives 16 x 16 cells a side.
TriMesh cube(const SceneParams& p) {
  Builder b;
  int n = scaled(16, p.detail);
  b.box(Vec3(-1, -1, -1), Vec3(1, 1, 1), 2.0 / n);
  return b.mesh;
}

TriMesh sphere(const SceneParams& p) {
  Builder b;
  int levels = std::clamp(static_cast<int>(std::lround(4 + std::log2(p.detail))), 0, 8);
  b.icosphere(Vec3(0, 0, 0), 1.0, levels);
  return b.mesh;
}

using Generator = TriMesh (*)(const SceneParams&);
struct Entry {
  SceneInfo info;
  Generator make;
};
const std::vector<Entry>& entries() {
  static const std::vector<Entry> e = {
      {{"knot", "(2,3) torus-knot tube, ~25k triangles", "sphere:300"}, knot},
      {{"terrain", "fractal heightfield 100x100 (\"mountains\"), ~33k triangles", "hemisphere:400"}, terrain},
      {{"city", "blocks of buildings on a 200x200 ground plane, ~14k triangles (detail 2: ~56k)", "hemisphere:400"},
       city},
      {{"turbine", "wind turbine: tower, nacelle, hub, three blades, ~13k triangles", "sphere:300"}, turbine},
      {{"statue", "figure (legs, torso, arms, head) on a plinth, ~11k triangles", "hemisphere:300"}, statue},
      {{"cube", "cube [-1,1]^3 with 16x16 cells a side, 3072 triangles", "sphere:300"}, cube},
      {{"sphere", "unit icosphere, 5120 triangles", "sphere:300"}, sphere},
  };
  return e;
}

}  // namespace

const std::vector<SceneInfo>& scene_catalogue() {
  static const std::vector<SceneInfo> infos = [] {
    std::vector<SceneInfo> v;
    for (const auto& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

bool is_scene(const std::string& name) {
  for (const auto& e : entries())
    if (e.info.name == name) return true;
  return false;
}

TriMesh make_scene(const std::string& name, const SceneParams& params) {
  if (!(params.detail > 0 && params.detail <= 16))
    throw InputError("", "", fmt::format("scene detail {} out of range (0, 16]", params.detail));
  for (const auto& e : entries()) {
    if (e.info.name != name) continue;
    TriMesh m = e.make(params);
    MeshReport r;
    clean_mesh(m, r, "scene " + name);
    return m;
  }
  std::string names;
  for (const auto& e : entries()) names += (names.empty() ? "" : ", ") + e.info.name;
  throw InputError("", "", fmt::format("unknown scene '{}' (known: {})", name, names));
}

}  // namespace vp
