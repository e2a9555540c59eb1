// Coverage pictures (Kaba Fig. 5 and Fig. 2): the instance's mesh ray-cast with
// Embree from a chosen or automatic viewpoint, each face coloured by the view
// that first covers it in the solution's selection order, uncovered faces
// grey, optionally green / red for faces seen by one / several chosen views,
// with the chosen cameras drawn. Also a PLY of the mesh with per-face colours
// and camera frusta (MeshLab and Blender read it).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "solution/solution.hpp"
#include "views/views.hpp"

namespace vp {

struct RenderOptions {
  int width = 800, height = 600;
  std::optional<View> eye;  // automatic when empty: above one side of the bounding box
  std::string up = "z";     // the scene's up axis for the automatic eye (views.hpp, up_rotation)
  double fov_deg = 45;
  bool overlap = false;  // Kaba Fig. 2: green = seen by one chosen view, red = by several
  bool draw_cameras = true;
  std::vector<std::vector<Vec3>> paths;  // tours to draw as polylines, one colour per robot
  // A band under the picture: instance, solver, views and coverage, the
  // colour key (views, uncovered; robots with their start markers), and with
  // tours a scale bar in scene units at the depth of the scene's centre.
  bool caption = false;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const auto* p = &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
};

// Colour of the k-th selected view (golden-ratio hues, fully saturated).
std::array<std::uint8_t, 3> view_colour(std::size_t k);
// Colour of the r-th robot's tour.
std::array<std::uint8_t, 3> tour_colour(std::size_t r);
inline constexpr std::array<std::uint8_t, 3> kUncovered{150, 150, 150};
inline constexpr std::array<std::uint8_t, 3> kBackground{255, 255, 255};

// Per-face base colour (before shading) for the solution.
std::vector<std::array<std::uint8_t, 3>> face_colours(const Instance& inst, const Solution& sol, bool overlap);

// Throws InputError when the instance carries no mesh (e.g. OR-Library).
Image render_coverage(const Instance& inst, const Solution& sol, const RenderOptions& opt);
// The picture's format from its file name: JPEG for .jpg / .jpeg, PNG for
// .png, a name without extension or "-" (standard output); another
// extension is an InputError naming the file (check it before the work).
void check_picture_path(const std::string& path);
void write_picture(const Image& img, const std::string& path);
void write_coverage_ply(const Instance& inst, const Solution& sol, const std::string& path, bool overlap);

}  // namespace vp
