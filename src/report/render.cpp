#include "report/render.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <filesystem>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>

#include "core/error.hpp"
#include "report/annotate.hpp"
#include "solution/verify.hpp"
#include "core/io.hpp"
#include "visibility/ray_scene.hpp"

namespace vp {

std::array<std::uint8_t, 3> view_colour(std::size_t k) {
  double h = std::fmod(0.13 + 0.618033988749895 * static_cast<double>(k), 1.0) * 6.0;
  double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  auto c = [](double v) { return static_cast<std::uint8_t>(std::lround(40 + 215 * v)); };
  return {c(r), c(g), c(b)};
}

std::array<std::uint8_t, 3> tour_colour(std::size_t r) {
  static constexpr std::array<std::array<std::uint8_t, 3>, 4> kTourColours{
      {{20, 40, 200}, {230, 120, 0}, {0, 150, 60}, {160, 0, 160}}};
  return kTourColours[r % kTourColours.size()];
}

constexpr std::array<std::uint8_t, 3> kSeenOnce{60, 190, 60}, kSeenTwice{210, 50, 50};

std::vector<std::array<std::uint8_t, 3>> face_colours(const Instance& inst, const Solution& sol, bool overlap) {
  std::vector<std::array<std::uint8_t, 3>> col(inst.num_faces(), kUncovered);
  std::vector<int> count(inst.num_faces(), 0);
  for (std::size_t k = 0; k < sol.selected.size(); ++k) {
    ViewId v = sol.selected[k];
    if (v.index() >= inst.num_views())
      throw InputError("", "", fmt::format("solution names unknown view {}", v.value()));
    for (FaceId f : inst.faces_of(v))
      if (count[f.index()]++ == 0 && !overlap) col[f.index()] = view_colour(k);
  }
  if (overlap) {
    for (std::size_t i = 0; i < inst.num_faces(); ++i) {
      if (count[i] == 1)
        col[i] = kSeenOnce;
      else if (count[i] > 1)
        col[i] = kSeenTwice;
    }
  }
  return col;
}

namespace {
// Above one side of the box holding the mesh and, when drawn, the tours.
View automatic_eye(const TriMesh& mesh, const std::vector<std::vector<Vec3>>& paths, const std::string& up) {
  const Eigen::Matrix3d frame = up_rotation(up, "--up");
  Aabb b = mesh.bounds();
  for (const auto& p : paths)
    for (const auto& q : p) b.extend(q);
  Vec3 c = b.centre();
  double r = 0.5 * b.diagonal();
  View v;
  Vec3 dir = frame * Vec3(0.55, -0.75, 0.45).normalized();
  v.position = c + 2.6 * r * dir;
  v.direction = -dir;
  v.up = frame * Vec3::UnitZ();
  return v;
}

void put(Image& img, int x, int y, const std::array<std::uint8_t, 3>& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  auto* p = &img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x)];
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

// The caption's key: the first views' colours (or the overlap classes),
// uncovered grey, and the robots' tours with their start markers.
std::vector<KeyEntry> coverage_key(const Solution& sol, const RenderOptions& opt) {
  std::vector<KeyEntry> key;
  constexpr std::size_t kShown = 8;
  if (opt.overlap) {
    key.push_back({kSeenOnce, "seen by one chosen view"});
    key.push_back({kSeenTwice, "seen by several"});
  } else {
    for (std::size_t k = 0; k < std::min(kShown, sol.selected.size()); ++k)
      key.push_back({view_colour(k), fmt::format("{}. view {}", k + 1, sol.selected[k].value())});
    if (sol.selected.size() > kShown)
      key.push_back({{0, 0, 0}, fmt::format("... {} more", sol.selected.size() - kShown), KeyEntry::Mark::None});
  }
  key.push_back({kUncovered, opt.overlap ? "not seen" : "uncovered"});
  for (std::size_t r = 0; r < opt.paths.size(); ++r)
    key.push_back({tour_colour(r), fmt::format("robot {}", r + 1), KeyEntry::Mark::Line});
  if (!opt.paths.empty()) key.push_back({{0, 0, 0}, "start", KeyEntry::Mark::Dot});
  return key;
}
}  // namespace

Image render_coverage(const Instance& inst, const Solution& sol, const RenderOptions& opt) {
  if (!inst.has_mesh())
    throw InputError("", "", "the instance carries no mesh to render (extract it with vpbench extract)");
  if (opt.width < 1 || opt.height < 1 || opt.width > 16384 || opt.height > 16384)
    throw InputError("", "", "image size must be in [1, 16384]");
  const auto colours = face_colours(inst, sol, opt.overlap);
  RayScene scene(inst.mesh);
  View eye = opt.eye ? *opt.eye : automatic_eye(inst.mesh, opt.paths, opt.up);
  CameraFrame f = camera_frame(eye);
  const double t = std::tan(0.5 * opt.fov_deg * std::numbers::pi / 180);
  const double aspect = static_cast<double>(opt.width) / opt.height;
  Image img{opt.width, opt.height,
            std::vector<std::uint8_t>(3 * static_cast<std::size_t>(opt.width) * opt.height, 255)};
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(opt.width) * opt.height);
  for (int y = 0; y < opt.height; ++y)
    for (int x = 0; x < opt.width; ++x) {
      double u = (2.0 * (x + 0.5) / opt.width - 1.0) * t * aspect, w = (1.0 - 2.0 * (y + 0.5) / opt.height) * t;
      rays.push_back(Ray{eye.position, (f.forward + u * f.right + w * f.up).normalized(), 1e30});
    }
  std::vector<Hit> hits;
  scene.intersect(rays, hits);
  for (int y = 0; y < opt.height; ++y)
    for (int x = 0; x < opt.width; ++x) {
      const Hit& h = hits[static_cast<std::size_t>(y) * opt.width + x];
      if (h.face < 0) continue;
      // Headlight shading keeps the shape readable; colours stay recognisable.
      double shade = 0.55 + 0.45 * std::abs(scene.faces().normal[h.face].dot(
                                       rays[static_cast<std::size_t>(y) * opt.width + x].direction));
      auto c = colours[h.face];
      put(img, x, y,
          {static_cast<std::uint8_t>(c[0] * shade), static_cast<std::uint8_t>(c[1] * shade),
           static_cast<std::uint8_t>(c[2] * shade)});
    }
  auto project = [&](const Vec3& p, int& px, int& py) {
    Vec3 d = p - eye.position;
    double z = d.dot(f.forward);
    if (z <= 1e-9) return false;
    px = static_cast<int>(std::lround(((d.dot(f.right) / (z * t * aspect)) + 1) * 0.5 * opt.width - 0.5));
    py = static_cast<int>(std::lround((1 - d.dot(f.up) / (z * t)) * 0.5 * opt.height - 0.5));
    return true;
  };
  // Tours: each segment sampled densely enough to draw a connected 2-pixel
  // line, a black square at the start.
  for (std::size_t r = 0; r < opt.paths.size(); ++r) {
    const auto& path = opt.paths[r];
    for (std::size_t k = 1; k < path.size(); ++k) {
      int ax, ay, bx, by;
      if (!project(path[k - 1], ax, ay) || !project(path[k], bx, by)) continue;
      int steps = std::max(1, std::max(std::abs(bx - ax), std::abs(by - ay)));
      if (steps > 20000) continue;
      for (int s = 0; s <= steps; ++s) {
        Vec3 q = path[k - 1] + (path[k] - path[k - 1]) * (static_cast<double>(s) / steps);
        int qx, qy;
        if (!project(q, qx, qy)) continue;
        for (int dy = 0; dy <= 1; ++dy)
          for (int dx = 0; dx <= 1; ++dx) put(img, qx + dx, qy + dy, tour_colour(r));
      }
    }
    int sx, sy;
    if (!path.empty() && project(path.front(), sx, sy))
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) put(img, sx + dx, sy + dy, {0, 0, 0});
  }
  if (opt.draw_cameras && inst.has_geometry()) {
    const double r = 0.5 * inst.mesh.bounds().diagonal();
    for (std::size_t k = 0; k < sol.selected.size(); ++k) {
      const View& v = inst.views[sol.selected[k].index()];
      auto c = opt.overlap ? std::array<std::uint8_t, 3>{20, 20, 20} : view_colour(k);
      int px, py;
      if (!project(v.position, px, py)) continue;
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          put(img, px + dx, py + dy,
              (std::abs(dx) == 3 || std::abs(dy) == 3) ? std::array<std::uint8_t, 3>{0, 0, 0} : c);
      // The viewing direction as a line of 15 % of the scene radius.
      for (int s = 0; s <= 60; ++s) {
        int qx, qy;
        if (project(v.position + (0.15 * r * s / 60) * v.direction, qx, qy)) put(img, qx, qy, {0, 0, 0});
      }
    }
  }
  if (!opt.caption) return img;
  // The coverage as the verifier recomputes it from the instance, not the
  // solution's own claim.
  std::vector<std::string> lines{fmt::format("{}: {}, {} views, coverage {:.2f} % (rcc {:g})", inst.name, sol.solver,
                                             sol.selected.size(), 100 * verify(inst, sol).coverage, sol.rcc)};
  if (!opt.paths.empty())
    lines.push_back(fmt::format("{} tour(s); scale bar at the depth of the scene centre", opt.paths.size()));
  Image out = with_caption(img, lines, coverage_key(sol, opt));
  const double depth = (inst.mesh.bounds().centre() - eye.position).dot(f.forward);
  if (!opt.paths.empty() && depth > 0)
    draw_scale_bar(out, 16, opt.height - 36, opt.width / (2 * depth * t * aspect), "units");
  return out;
}

namespace {
enum class PictureFormat { Png, Jpeg };

PictureFormat picture_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (path == "-" || ext.empty() || ext == ".png") return PictureFormat::Png;
  if (ext == ".jpg" || ext == ".jpeg") return PictureFormat::Jpeg;
  throw InputError(path, "", fmt::format("pictures are written as .png or .jpg/.jpeg, not {}", ext));
}
}  // namespace

void check_picture_path(const std::string& path) { picture_format(path); }

void write_picture(const Image& img, const std::string& path) {
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) {
    static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size);
  };
  const bool ok = picture_format(path) == PictureFormat::Jpeg
                      ? stbi_write_jpg_to_func(sink, &bytes, img.width, img.height, 3, img.rgb.data(), 90)
                      : stbi_write_png_to_func(sink, &bytes, img.width, img.height, 3, img.rgb.data(), img.width * 3);
  if (!ok) throw std::runtime_error("picture encoding failed");
  write_file_atomic(path,
                    [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

void write_coverage_ply(const Instance& inst, const Solution& sol, const std::string& path, bool overlap) {
  if (!inst.has_mesh()) throw InputError("", "", "the instance carries no mesh (extract it with vpbench extract)");
  const auto colours = face_colours(inst, sol, overlap);
  const TriMesh& m = inst.mesh;
  const double r = 0.5 * m.bounds().diagonal();
  // Each chosen camera as a frustum pyramid (apex + 4 base corners, 4 sides).
  std::vector<Vec3> verts = m.vertices;
  std::vector<std::array<std::int32_t, 3>> tris = m.triangles;
  std::vector<std::array<std::uint8_t, 3>> tri_col = colours;
  if (inst.has_geometry() && inst.camera) {
    const double th = std::tan(0.5 * inst.camera->hfov_deg * std::numbers::pi / 180);
    const double tv = std::tan(0.5 * inst.camera->vfov_deg * std::numbers::pi / 180);
    for (std::size_t k = 0; k < sol.selected.size(); ++k) {
      const View& v = inst.views[sol.selected[k].index()];
      CameraFrame f = camera_frame(v);
      const double d = 0.12 * r;
      auto base = static_cast<std::int32_t>(verts.size());
      verts.push_back(v.position);
      for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        verts.push_back(v.position + d * (f.forward + sx * th * f.right + sy * tv * f.up));
      for (int s = 0; s < 4; ++s) {
        tris.push_back({base, base + 1 + s, base + 1 + (s + 1) % 4});
        tri_col.push_back(view_colour(k));
      }
    }
  }
  write_file_atomic(path, [&](std::ostream& out) {
    fmt::print(out, "ply\nformat ascii 1.0\ncomment vpbench coverage of {} by {}\n", inst.name, sol.solver);
    fmt::print(out, "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n", verts.size());
    fmt::print(out, "element face {}\nproperty list uchar int vertex_indices\n", tris.size());
    fmt::print(out, "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n");
    for (const auto& p : verts) fmt::print(out, "{} {} {}\n", p.x(), p.y(), p.z());
    for (std::size_t i = 0; i < tris.size(); ++i)
      fmt::print(out, "3 {} {} {} {} {} {}\n", tris[i][0], tris[i][1], tris[i][2], tri_col[i][0], tri_col[i][1],
                 tri_col[i][2]);
  });
}

}  // namespace vp
