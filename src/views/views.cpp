#include "views/views.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "core/io.hpp"
#include "core/json.hpp"

namespace vp {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

bool to_double(std::string_view s, double& out) {
  const char* b = s.data();
  if (!s.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

// "key=value,key=value" into a map; a bare first item is stored under "".
std::map<std::string, std::string> parse_kv(const std::string& spec, const std::string& what) {
  std::map<std::string, std::string> kv;
  if (spec.empty()) return kv;
  bool first = true;
  for (const auto& item : split(spec, ',')) {
    auto eq = item.find('=');
    if (eq == std::string::npos) {
      if (!first) throw InputError("", "", fmt::format("{}: '{}' is not key=value", what, item));
      kv[""] = item;
    } else {
      kv[item.substr(0, eq)] = item.substr(eq + 1);
    }
    first = false;
  }
  return kv;
}

double get_real(std::map<std::string, std::string>& kv, const std::string& key, double def, const std::string& what) {
  auto it = kv.find(key);
  if (it == kv.end()) return def;
  double v;
  if (!to_double(it->second, v))
    throw InputError("", "", fmt::format("{}: {}='{}' is not a number", what, key, it->second));
  kv.erase(it);
  return v;
}

void reject_unknown(const std::map<std::string, std::string>& kv, const std::string& what) {
  for (const auto& [k, v] : kv) throw InputError("", "", fmt::format("{}: unknown key '{}'", what, k.empty() ? v : k));
}

int count_arg(std::map<std::string, std::string>& kv, const std::string& what, int def) {
  auto it = kv.find("");
  if (it == kv.end()) return def;
  int n = 0;
  auto [p, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), n);
  if (ec != std::errc() || p != it->second.data() + it->second.size() || n < 1 || n > 1'000'000)
    throw InputError("", "", fmt::format("{}: view count '{}' must be an integer in [1, 1000000]", what, it->second));
  kv.erase(it);
  return n;
}

struct Sphere {
  Vec3 centre;
  double radius;
};
Sphere bounding_sphere(const TriMesh& mesh) {
  Aabb b = mesh.bounds();
  Vec3 c = b.centre();
  double r = 0;
  for (const auto& v : mesh.vertices) r = std::max(r, (v - c).norm());
  return {c, r};
}

std::string take_up(std::map<std::string, std::string>& kv) {
  auto it = kv.find("up");
  if (it == kv.end()) return "z";
  std::string axis = it->second;
  kv.erase(it);
  return axis;
}

// Looking from pos at target, rolled so that `up` points up in the image
// (another axis when looking along it).
View look_at(const Vec3& pos, const Vec3& target, const Eigen::Matrix3d& frame) {
  View v;
  v.position = pos;
  v.direction = (target - pos).normalized();
  const Vec3 up = frame * Vec3::UnitZ();
  v.up = std::abs(v.direction.dot(up)) > 0.999 ? Vec3(frame * Vec3::UnitY()) : up;
  return v;
}

// Fibonacci lattice: near-uniform directions; `upper` keeps z >= sin(min_elev).
std::vector<Vec3> fibonacci(int n, bool upper, double min_elev) {
  std::vector<Vec3> d;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  const double zlo = upper ? std::sin(min_elev) : -1.0;
  for (int i = 0; i < n; ++i) {
    double z = 1.0 - (i + 0.5) / n * (1.0 - zlo);
    double r = std::sqrt(std::max(0.0, 1 - z * z));
    double a = golden * i;
    d.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return d;
}

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

// The rotation taking +z to the scene's up axis (x, y, z, -x, -y, -z): the
// generators build their poses with z up and turn them by it. Exact
// permutations with signs, so z-up poses are unchanged to the bit.
Eigen::Matrix3d up_rotation(const std::string& axis, const std::string& what) {
  Eigen::Matrix3d r;
  if (axis == "z")
    r.setIdentity();
  else if (axis == "-z")
    r << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  else if (axis == "y")
    r << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  else if (axis == "-y")
    r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  else if (axis == "x")
    r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  else if (axis == "-x")
    r << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  else
    throw InputError("", "", fmt::format("{}: up='{}' must be one of x, y, z, -x, -y, -z", what, axis));
  return r;
}

void Camera::validate(const std::string& source) const {
  auto bad = [&](const std::string& why) { throw InputError(source, "", "invalid camera: " + why); };
  if (!(hfov_deg > 0 && hfov_deg < 180)) bad(fmt::format("hfov {} must be in (0, 180) degrees", hfov_deg));
  if (!(vfov_deg > 0 && vfov_deg < 180)) bad(fmt::format("vfov {} must be in (0, 180) degrees", vfov_deg));
  if (!(near >= 0)) bad(fmt::format("near {} must be >= 0", near));
  if (!(far > near)) bad(fmt::format("near {} must be less than far {}", near, far));
  if (!(incidence_deg > 0 && incidence_deg <= 90))
    bad(fmt::format("incidence {} must be in (0, 90] degrees", incidence_deg));
  if (width < 1 || height < 1 || width > 16384 || height > 16384) bad("width and height must be in [1, 16384]");
}

Camera parse_camera(const std::string& spec, Camera cam) {
  auto kv = parse_kv(spec, "--camera");
  if (kv.count("")) throw InputError("", "", fmt::format("--camera: '{}' is not key=value", kv[""]));
  cam.hfov_deg = get_real(kv, "hfov", cam.hfov_deg, "--camera");
  cam.vfov_deg = get_real(kv, "vfov", cam.vfov_deg, "--camera");
  cam.near = get_real(kv, "near", cam.near, "--camera");
  cam.far = get_real(kv, "far", cam.far, "--camera");
  cam.incidence_deg = get_real(kv, "incidence", cam.incidence_deg, "--camera");
  cam.width = static_cast<int>(get_real(kv, "width", cam.width, "--camera"));
  cam.height = static_cast<int>(get_real(kv, "height", cam.height, "--camera"));
  reject_unknown(kv, "--camera");
  return cam;
}

void resolve_camera_limits(Camera& cam, const Aabb& b) {
  double r = 0.5 * b.diagonal();
  if (cam.far <= 0) cam.far = 4.0 * r;
  if (cam.near < 0) cam.near = 0.01 * r;
}

CameraFrame camera_frame(const View& v) {
  CameraFrame f;
  f.forward = v.direction.normalized();
  Vec3 up = v.up;
  if (up.cross(f.forward).norm() < 1e-9) up = f.forward.unitOrthogonal();
  f.right = f.forward.cross(up).normalized();
  f.up = f.right.cross(f.forward);
  return f;
}

std::vector<View> read_view_file(const std::string& path) {
  return parse_views(read_file(path), std::filesystem::path(path).extension().string() == ".json", path);
}

std::vector<View> parse_views(const std::string& text, bool json, const std::string& path) {
  std::vector<View> views;
  auto check = [&](View& v, const std::string& pos) {
    if (!v.position.allFinite() || !v.direction.allFinite() || !v.up.allFinite() || !std::isfinite(v.cost))
      throw InputError(path, pos, "non-finite value");
    if (v.direction.norm() < 1e-12) throw InputError(path, pos, "view direction is zero");
    if (!(v.cost > 0)) throw InputError(path, pos, fmt::format("view cost {} must be > 0", v.cost));
    v.direction.normalize();
    views.push_back(v);
  };
  if (json) {
    nlohmann::json j = parse_json(text, path);
    const nlohmann::json& arr = j.is_object() && j.contains("views") ? j["views"] : j;
    if (!arr.is_array()) throw InputError(path, "", "expected an array of views or {\"views\": [...]}");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const auto& o = arr[i];
      std::string pos = fmt::format("view {}", i);
      auto vec = [&](const char* key, bool required, Vec3 def) -> Vec3 {
        if (!o.is_object() || !o.contains(key)) {
          if (required) throw InputError(path, pos, fmt::format("missing \"{}\"", key));
          return def;
        }
        const auto& a = o[key];
        if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
          throw InputError(path, pos, fmt::format("\"{}\" must be an array of 3 numbers", key));
        return Vec3(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
      };
      View v;
      v.position = vec("position", true, {});
      v.direction = vec("direction", true, {});
      v.up = vec("up", false, Vec3::UnitZ());
      if (o.contains("cost")) {
        if (!o["cost"].is_number()) throw InputError(path, pos, "\"cost\" must be a number");
        v.cost = o["cost"].get<double>();
      }
      check(v, pos);
    }
  } else {
    std::istringstream in(text);
    std::string line;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      auto cells = split(line, ',');
      std::vector<double> x;
      bool numeric = true;
      for (auto& c : cells) {
        auto b = c.find_first_not_of(" \t"), e = c.find_last_not_of(" \t");
        std::string t = b == std::string::npos ? "" : c.substr(b, e - b + 1);
        double d;
        if (!to_double(t, d)) {
          numeric = false;
          break;
        }
        x.push_back(d);
      }
      std::string pos = fmt::format("line {}", lineno);
      if (!numeric) {
        if (views.empty() && lineno == 1) continue;  // a header line
        throw InputError(path, pos, "expected numbers separated by commas");
      }
      if (x.size() != 6 && x.size() != 7 && x.size() != 9 && x.size() != 10)
        throw InputError(path, pos, fmt::format("expected 6, 7, 9 or 10 columns, got {}", x.size()));
      View v;
      v.position = Vec3(x[0], x[1], x[2]);
      v.direction = Vec3(x[3], x[4], x[5]);
      if (x.size() >= 9) v.up = Vec3(x[6], x[7], x[8]);
      if (x.size() == 7) v.cost = x[6];
      if (x.size() == 10) v.cost = x[9];
      check(v, pos);
    }
  }
  if (views.empty()) throw InputError(path, "", "no views in file");
  return views;
}

std::vector<View> generate_views(const std::string& spec, const TriMesh& mesh) {
  auto colon = spec.find(':');
  std::string kind = spec.substr(0, colon);
  std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  std::string what = "--views " + spec;
  if (kind == "file") {
    if (rest.empty()) throw InputError("", "", "--views file:PATH needs a path");
    return read_view_file(rest);
  }
  auto kv = parse_kv(rest, what);
  const Eigen::Matrix3d frame = up_rotation(take_up(kv), what);
  Sphere bs = bounding_sphere(mesh);
  std::vector<View> views;
  if (kind == "sphere" || kind == "hemisphere") {
    int n = count_arg(kv, what, kind == "sphere" ? 300 : 400);
    double factor = get_real(kv, "radius", 2.0, what);
    double min_elev = get_real(kv, "min_elevation", 10.0, what) * kDeg;
    if (!(factor > 0)) throw InputError("", "", what + ": radius must be > 0");
    reject_unknown(kv, what);
    for (const Vec3& d : fibonacci(n, kind == "hemisphere", min_elev))
      views.push_back(look_at(bs.centre + factor * bs.radius * (frame * d), bs.centre, frame));
  } else if (kind == "normals") {
    int n = count_arg(kv, what, 300);
    double standoff = get_real(kv, "standoff", 0.5 * bs.radius, what);
    auto seed = static_cast<std::uint64_t>(get_real(kv, "seed", 1, what));
    if (!(standoff > 0)) throw InputError("", "", what + ": standoff must be > 0");
    reject_unknown(kv, what);
    FaceGeometry g = face_geometry(mesh);
    std::vector<double> cdf(g.area.size());
    double acc = 0;
    for (std::size_t f = 0; f < g.area.size(); ++f) cdf[f] = (acc += g.area[f]);
    // Stratified area sampling: one face per equal-area stratum, jittered.
    std::uint64_t s = seed;
    for (int i = 0; i < n; ++i) {
      double u = (i + static_cast<double>(splitmix(s) >> 11) * 0x1.0p-53) / n * acc;
      auto f = static_cast<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
      f = std::min(f, cdf.size() - 1);
      views.push_back(look_at(g.centroid[f] + standoff * g.normal[f], g.centroid[f], frame));
    }
  } else if (kind == "grid") {
    // Built in the frame where `up` is z, then turned back.
    Aabb b;
    for (const auto& p : mesh.vertices) b.extend(frame.transpose() * p);
    double spacing = get_real(kv, "spacing", std::max(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y()) / 10.0, what);
    double height = get_real(kv, "height", 1.7, what);
    int yaw = static_cast<int>(get_real(kv, "yaw", 8, what));
    std::vector<double> pitches{0.0};
    if (auto it = kv.find("pitch"); it != kv.end()) {
      pitches.clear();
      for (const auto& p : split(it->second, ';')) {
        double d;
        if (!to_double(p, d) || d <= -90 || d >= 90)
          throw InputError("", "", what + ": pitch must be degrees in (-90, 90)");
        pitches.push_back(d);
      }
      kv.erase(it);
    }
    reject_unknown(kv, what);
    if (!(spacing > 0) || yaw < 1 || yaw > 360)
      throw InputError("", "", what + ": spacing must be > 0 and yaw in [1, 360]");
    for (double y = b.lo.y() + spacing / 2; y < b.hi.y(); y += spacing)
      for (double x = b.lo.x() + spacing / 2; x < b.hi.x(); x += spacing)
        for (int k = 0; k < yaw; ++k)
          for (double pitch : pitches) {
            double a = 2 * kPi * k / yaw, p = pitch * kDeg;
            View v;
            v.position = frame * Vec3(x, y, b.lo.z() + height);
            v.direction = frame * Vec3(std::cos(p) * std::cos(a), std::cos(p) * std::sin(a), std::sin(p));
            v.up = frame * Vec3::UnitZ();
            views.push_back(v);
          }
  } else {
    throw InputError("", "",
                     fmt::format("--views: unknown generator '{}' (sphere, hemisphere, normals, grid, file)", kind));
  }
  if (views.empty()) throw InputError("", "", what + ": generated no views");
  return views;
}

std::string up_axis_of(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos || spec.compare(0, colon, "file") == 0) return "z";
  auto kv = parse_kv(spec.substr(colon + 1), "--views " + spec);
  return take_up(kv);
}

std::string with_up_axis(const std::string& spec, const std::string& axis) {
  if (axis.empty()) return spec;
  const std::string what = "--up " + axis;
  up_rotation(axis, what);
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "file")
    throw InputError("", "", what + ": views from a file carry their own up vectors (--views " + spec + ")");
  const std::string rest = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (parse_kv(rest, "--views " + spec).count("up"))
    throw InputError("", "", fmt::format("{} and --views {}: the up axis is given twice", what, spec));
  return spec + (rest.empty() ? ":" : ",") + "up=" + axis;
}

void check_views_spec(const std::string& spec) {
  // A tetrahedron stands in for the mesh: every generator's parameters are
  // checked the same whatever the mesh is.
  TriMesh tetra;
  tetra.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tetra.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  generate_views(spec, tetra);
}

void check_camera_spec(const std::string& spec) {
  Camera cam = parse_camera(spec);
  if (cam.near < 0) cam.near = 0;
  if (cam.far <= 0) cam.far = 2 * cam.near + 1;
  cam.validate("--camera " + spec);
}

}  // namespace vp
