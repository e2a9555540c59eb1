#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "instance/formats.hpp"
#include "mesh/scenes.hpp"
#include "report/annotate.hpp"
#include "report/render.hpp"
#include "solvers/solver.hpp"
#include "test_util.hpp"
#include "visibility/extract.hpp"

namespace vp {
namespace {

TEST(Render, PixelsShowTheColoursOfTheCoveringViews) {
  // The 12-triangle cube seen by its 6 axis views: each side belongs to one view.
  TriMesh cube = make_scene("cube", {0.0625, 1});
  std::vector<View> views;
  for (int a = 0; a < 3; ++a)
    for (double s : {1.0, -1.0}) {
      View v;
      v.position = Vec3::Zero();
      v.position[a] = 5 * s;
      v.direction = -v.position.normalized();
      v.up = a == 2 ? Vec3::UnitY() : Vec3::UnitZ();
      views.push_back(v);
    }
  Camera cam;
  cam.near = 0.1;
  cam.far = 20;
  Instance inst = extract_instance(cube, views, cam, {});
  RunOptions o;
  o.solver = "greedy";
  Solution sol = run_solver(inst, "cube", o);
  ASSERT_EQ(sol.selected.size(), 6u);
  RenderOptions ro;
  ro.width = 64;
  ro.height = 48;
  ro.draw_cameras = false;
  for (int k = 0; k < 6; ++k) {
    // Look straight at the side of the k-th selected view, from its position.
    ro.eye = inst.views[sol.selected[k].index()];
    Image img = render_coverage(inst, sol, ro);
    ASSERT_EQ(img.width, 64);
    ASSERT_EQ(img.height, 48);
    auto expect = view_colour(static_cast<std::size_t>(k));
    auto got = img.at(32, 24);  // head-on: shade 1, the exact colour
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expect[c], 1) << "view " << k << " channel " << c;
    EXPECT_EQ(img.at(0, 0), kBackground);
  }
  // Overlap mode: every face is seen by exactly one chosen view: green.
  ro.overlap = true;
  ro.eye = inst.views[sol.selected[0].index()];
  auto g = render_coverage(inst, sol, ro).at(32, 24);
  EXPECT_GT(g[1], g[0]);
  // Uncovered faces are grey: render an empty selection.
  Solution none = sol;
  none.selected.clear();
  ro.overlap = false;
  auto u = render_coverage(inst, none, ro).at(32, 24);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(u[c], kUncovered[c], 1);
  // PNG, JPEG (by the name) and PLY files are written; another picture
  // extension is refused before the work, and nothing is written; an
  // instance without a mesh is refused.
  auto dir = test::temp_dir();
  const Image picture = render_coverage(inst, sol, ro);
  write_picture(picture, (dir / "c.png").string());
  EXPECT_EQ(test::read_text(dir / "c.png").substr(1, 3), "PNG");
  write_picture(picture, (dir / "c.JPG").string());
  EXPECT_EQ(test::read_text(dir / "c.JPG").substr(0, 3), "\xFF\xD8\xFF");
  EXPECT_THROW(check_picture_path((dir / "c.gif").string()), InputError);
  EXPECT_THROW(write_picture(picture, (dir / "c.gif").string()), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.gif"));
  write_coverage_ply(inst, sol, (dir / "c.ply").string(), false);
  EXPECT_NE(test::read_text(dir / "c.ply").find("property uchar red"), std::string::npos);
  Instance bare;
  bare.view_cost = {1};
  bare.face_weight = {1};
  bare.set_faces = {FaceId(0)};
  bare.set_offsets = {0, 1};
  bare.finalize("bare");
  EXPECT_THROW(render_coverage(bare, sol, ro), InputError);

  // With the caption: the same picture, and under it a band holding text
  // (black) and the first view's swatch, also for a name outside ASCII.
  ro.width = 500;
  ro.height = 300;
  ro.eye.reset();
  const Image plain = render_coverage(inst, sol, ro);
  ro.caption = true;
  inst.name = "w\xc3\xbcrfel\n";
  const Image captioned = render_coverage(inst, sol, ro);
  ASSERT_EQ(captioned.width, 500);
  ASSERT_GT(captioned.height, 300 + 2 * text_height(2));
  EXPECT_TRUE(std::equal(plain.rgb.begin(), plain.rgb.end(), captioned.rgb.begin()));
  int black = 0, swatch = 0;
  for (int y = 301; y < captioned.height; ++y)
    for (int x = 0; x < captioned.width; ++x) {
      black += captioned.at(x, y) == std::array<std::uint8_t, 3>{0, 0, 0};
      swatch += captioned.at(x, y) == view_colour(0);
    }
  EXPECT_GT(black, 200);
  EXPECT_GT(swatch, 50);
}

// A scale bar of a round length no longer than a fifth of the width, and
// metre ticks along the edges of a top-down picture.
TEST(Render, ScaleBarHasARoundLengthAndTheAxesTicks) {
  Image img{500, 200, std::vector<std::uint8_t>(3 * 500 * 200, 255)};
  draw_scale_bar(img, 20, 100, 7.0, "m");  // at most 100 px = 14.3 m: a 10-m bar of 70 px
  const std::array<std::uint8_t, 3> ink{0, 0, 0}, paper{255, 255, 255};
  EXPECT_EQ(img.at(20 + 35, 100), ink);
  EXPECT_EQ(img.at(20 + 69, 100), ink);
  EXPECT_EQ(img.at(20 + 75, 100), paper);
  Image map{500, 200, std::vector<std::uint8_t>(3 * 500 * 200, 255)};
  draw_metre_axes(map, -3.0, 0.0, 10.0);  // a tick every 20 m: x = 0 m at 30 px, 20 m at 230 px
  EXPECT_EQ(map.at(30, 199), ink);
  EXPECT_EQ(map.at(230, 199), ink);
  EXPECT_EQ(map.at(130, 199), paper);
}

}  // namespace
}  // namespace vp
