// Text and keys drawn into the pictures vpbench writes (render, render-map):
// a caption band under the picture with a colour key, and a scale bar in
// metres. Text uses stb_easy_font's segment font, drawn with integer scaling,
// so the pictures need no font files.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "report/render.hpp"

namespace vp {

using Rgb = std::array<std::uint8_t, 3>;

struct KeyEntry {
  enum class Mark { Swatch, Line, Dot, None };
  Rgb colour;
  std::string label;
  Mark mark = Mark::Swatch;
};

// The text's width and height in pixels at `scale` (1: the font's own size).
int text_width(const std::string& text, int scale);
int text_height(int scale);
void draw_text(Image& img, int x, int y, const std::string& text, Rgb colour, int scale);
void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb colour);

// The picture with a white band appended below it: the caption lines, then
// the key's entries in as many rows as the width needs.
Image with_caption(const Image& img, const std::vector<std::string>& lines, const std::vector<KeyEntry>& key);

// A bar of a round length (1, 2 or 5 times a power of ten `unit`s, at most
// a fifth of the width), labelled, its left end at (x, y) (y the bar's line).
void draw_scale_bar(Image& img, int x, int y, double pixels_per_unit, const std::string& unit);

// Ticks labelled in metres along the bottom and left edges of a top-down
// picture (north up), at round steps about 100 pixels apart: x0 and y0 are
// the metres at the left and bottom edges.
void draw_metre_axes(Image& img, double x0, double y0, double pixels_per_metre);

}  // namespace vp
