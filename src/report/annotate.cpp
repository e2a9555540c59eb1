#include "report/annotate.hpp"

#include <stb_easy_font.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace vp {

namespace {

// The font covers printable ASCII only: anything else (a UTF-8 name, a
// control character) is drawn as '?', never indexed past its tables.
std::string printable(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c < 32 || c > 126) c = '?';
  return s;
}

constexpr int kMargin = 8;

// Height of the font's one line (its advance from line to line).
constexpr int kLine = 12;

int key_entry_width(const KeyEntry& e, int scale) { return (14 + 6) * scale + text_width(e.label, scale); }

void draw_mark(Image& img, int x, int y, const KeyEntry& e, int scale) {
  const int h = 8 * scale;
  switch (e.mark) {
    case KeyEntry::Mark::Swatch:
      fill_rect(img, x, y, x + 14 * scale, y + h, {0, 0, 0});
      fill_rect(img, x + 1, y + 1, x + 14 * scale - 1, y + h - 1, e.colour);
      break;
    case KeyEntry::Mark::Line:
      fill_rect(img, x, y + h / 2 - scale, x + 14 * scale, y + h / 2 + scale, e.colour);
      break;
    case KeyEntry::Mark::Dot:
      fill_rect(img, x + 4 * scale, y + scale, x + 10 * scale, y + 7 * scale, e.colour);
      break;
    case KeyEntry::Mark::None:
      break;
  }
}

}  // namespace

int text_width(const std::string& text, int scale) {
  std::string s = printable(text);
  return stb_easy_font_width(s.data()) * scale;
}

int text_height(int scale) { return kLine * scale; }

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb colour) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width), y1 = std::min(y1, img.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      auto* p = &img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x)];
      p[0] = colour[0], p[1] = colour[1], p[2] = colour[2];
    }
}

void draw_text(Image& img, int x, int y, const std::string& text, Rgb colour, int scale) {
  std::string s = printable(text);
  // 64 bytes (one quad) per segment; a glyph has at most a dozen segments.
  std::vector<char> quads(64 * 16 * (s.size() + 1));
  const int n = stb_easy_font_print(0, 0, s.data(), nullptr, quads.data(), static_cast<int>(quads.size()));
  for (int q = 0; q < n; ++q) {
    const float* v0 = reinterpret_cast<const float*>(quads.data() + 64 * q);
    const float* v2 = reinterpret_cast<const float*>(quads.data() + 64 * q + 32);
    fill_rect(img, x + static_cast<int>(v0[0]) * scale, y + static_cast<int>(v0[1]) * scale,
              x + static_cast<int>(v2[0]) * scale, y + static_cast<int>(v2[1]) * scale, colour);
  }
}

Image with_caption(const Image& img, const std::vector<std::string>& lines, const std::vector<KeyEntry>& key) {
  const int scale = img.width >= 480 ? 2 : 1;
  const int row = text_height(scale);
  // Lay the key out in rows first, to know the band's height.
  std::vector<std::pair<int, int>> at;  // key entry -> (x, row)
  int x = kMargin, rows = key.empty() ? 0 : 1;
  for (const KeyEntry& e : key) {
    const int w = key_entry_width(e, scale);
    if (x > kMargin && x + w > img.width - kMargin) {
      x = kMargin;
      ++rows;
    }
    at.emplace_back(x, rows - 1);
    x += w + 12 * scale;
  }
  const int band = kMargin + row * static_cast<int>(lines.size() + rows) + kMargin;
  Image out{img.width, img.height + band, img.rgb};
  out.rgb.resize(3 * static_cast<std::size_t>(out.width) * out.height, 255);
  fill_rect(out, 0, img.height, out.width, img.height + 1, {120, 120, 120});
  int y = img.height + kMargin;
  for (const std::string& line : lines) {
    draw_text(out, kMargin, y, line, {0, 0, 0}, scale);
    y += row;
  }
  for (std::size_t i = 0; i < key.size(); ++i) {
    const int ex = at[i].first, ey = y + at[i].second * row;
    draw_mark(out, ex, ey, key[i], scale);
    draw_text(out, ex + 20 * scale, ey, key[i].label, {0, 0, 0}, scale);
  }
  return out;
}

namespace {
// 1, 2 or 5 times a power of ten, the largest at most `most`.
double round_length(double most) {
  double length = std::pow(10.0, std::floor(std::log10(most)));
  for (double f : {5.0, 2.0})
    if (length * f <= most) return length * f;
  return length;
}
}  // namespace

void draw_metre_axes(Image& img, double x0, double y0, double pixels_per_metre) {
  if (!(pixels_per_metre > 0) || !std::isfinite(pixels_per_metre)) return;
  const double step = round_length(std::max(1e-9, 200 / pixels_per_metre));
  const int scale = img.width >= 480 ? 2 : 1, tick = 5 * scale;
  for (double v = std::ceil(x0 / step) * step;; v += step) {
    const int x = static_cast<int>(std::lround((v - x0) * pixels_per_metre));
    if (x >= img.width) break;
    fill_rect(img, x, img.height - tick, x + scale, img.height, {0, 0, 0});
    draw_text(img, x + 2 * scale, img.height - tick - text_height(scale), fmt::format("{:g}", v), {0, 0, 0}, scale);
  }
  for (double v = std::ceil(y0 / step) * step;; v += step) {
    const int y = img.height - 1 - static_cast<int>(std::lround((v - y0) * pixels_per_metre));
    if (y < 0) break;
    fill_rect(img, 0, y, tick, y + scale, {0, 0, 0});
    // Not over the labels of the bottom edge.
    if (y < img.height - 2 * text_height(scale))
      draw_text(img, tick + 2 * scale, y - text_height(scale) / 2, fmt::format("{:g}", v), {0, 0, 0}, scale);
  }
}

void draw_scale_bar(Image& img, int x, int y, double pixels_per_unit, const std::string& unit) {
  if (!(pixels_per_unit > 0) || !std::isfinite(pixels_per_unit)) return;
  const double length = round_length(0.2 * img.width / pixels_per_unit);
  const int scale = img.width >= 480 ? 2 : 1;
  const int w = std::max(1, static_cast<int>(std::lround(length * pixels_per_unit)));
  const std::string label = fmt::format("{:g} {}", length, unit);
  fill_rect(img, x - 3 * scale, y - 6 * scale, x + std::max(w, text_width(label, scale)) + 3 * scale,
            y + 6 * scale + text_height(scale), {255, 255, 255});
  fill_rect(img, x, y - scale, x + w, y + scale, {0, 0, 0});
  fill_rect(img, x, y - 4 * scale, x + scale, y + 4 * scale, {0, 0, 0});
  fill_rect(img, x + w - scale, y - 4 * scale, x + w, y + 4 * scale, {0, 0, 0});
  draw_text(img, x, y + 5 * scale, label, {0, 0, 0}, scale);
}

}  // namespace vp
