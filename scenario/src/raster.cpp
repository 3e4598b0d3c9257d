#include "irk/scenario/raster.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "irk/errors.hpp"

namespace irk {
namespace {

// The project's 5x7 font, printable ASCII 32..126, one string of 35 cells per glyph (row by row,
// '#' set). Drawn for this project.
// clang-format off
const std::array<const char*, 95> kGlyphs = {{
  "..................................." /*   */, "..#....#....#....#....#.........#.." /* ! */,
  ".#.#..#.#..#.#....................." /* " */, ".#.#..#.#.#####.#.#.#####.#.#..#.#." /* # */,
  "..#...####.#.#...###...#.#.####...#" /* $ */, "##...##..#...#...#...#...#..##...##" /* % */,
  ".##..#..#..#.#...#...#.#.##..#..##." /* & */, "..#....#....#......................" /* ' */,
  "...#...#...#....#....#.....#.....#." /* ( */, ".#.....#.....#....#....#...#...#..." /* ) */,
  ".......#..#.#.#.###.#.#.#..#......." /* * */, ".......#....#..#####..#....#......." /* + */,
  ".....................##....#...#..." /* , */, "...............#####..............." /* - */,
  "..........................##...##.." /* . */, ".........#...#...#...#...#........." /* / */,
  ".###.#...##..###.#.###..##...#.###." /* 0 */, "..#...##....#....#....#....#...###." /* 1 */,
  ".###.#...#....#...#...#...#...#####" /* 2 */, "#####...#...#.....#.....##...#.###." /* 3 */,
  "...#...##..#.#.#..#.#####...#....#." /* 4 */, "######....####.....#....##...#.###." /* 5 */,
  "..##..#...#....####.#...##...#.###." /* 6 */, "#####....#...#...#...#....#....#..." /* 7 */,
  ".###.#...##...#.###.#...##...#.###." /* 8 */, ".###.#...##...#.####....#...#..##.." /* 9 */,
  ".......##...##.......##...##......." /* : */, ".......##...##.......##....#...#..." /* ; */,
  "...#...#...#...#.....#.....#.....#." /* < */, "..........#####.....#####.........." /* = */,
  ".#.....#.....#.....#...#...#...#..." /* > */, ".###.#...#....#...#...#.........#.." /* ? */,
  ".###.#...#....#.##.##.#.##.#.#.###." /* @ */, ".###.#...##...##...#######...##...#" /* A */,
  "####.#...##...#####.#...##...#####." /* B */, ".###.#...##....#....#....#...#.###." /* C */,
  "###..#..#.#...##...##...##..#.###.." /* D */, "######....#....####.#....#....#####" /* E */,
  "######....#....####.#....#....#...." /* F */, ".###.#...##....#.####...##...#.####" /* G */,
  "#...##...##...#######...##...##...#" /* H */, ".###...#....#....#....#....#...###." /* I */,
  "..###...#....#....#....#.#..#..##.." /* J */, "#...##..#.#.#..##...#.#..#..#.#...#" /* K */,
  "#....#....#....#....#....#....#####" /* L */, "#...###.###.#.##.#.##...##...##...#" /* M */,
  "#...##...###..##.#.##..###...##...#" /* N */, ".###.#...##...##...##...##...#.###." /* O */,
  "####.#...##...#####.#....#....#...." /* P */, ".###.#...##...##...##.#.##..#..##.#" /* Q */,
  "####.#...##...#####.#.#..#..#.#...#" /* R */, ".#####....#.....###.....#....#####." /* S */,
  "#####..#....#....#....#....#....#.." /* T */, "#...##...##...##...##...##...#.###." /* U */,
  "#...##...##...##...##...#.#.#...#.." /* V */, "#...##...##...##.#.##.#.##.#.#.#.#." /* W */,
  "#...##...#.#.#...#...#.#.#...##...#" /* X */, "#...##...#.#.#...#....#....#....#.." /* Y */,
  "#####....#...#...#...#...#....#####" /* Z */, ".###..#....#....#....#....#....###." /* [ */,
  "..........#.....#.....#.....#.....#" /* \ */, ".###....#....#....#....#....#..###." /* ] */,
  "..#...#.#.#...#...................." /* ^ */, "..............................#####" /* _ */,
  ".#.....#.....#....................." /* ` */, "...........###.....#.#####...#.####" /* a */,
  "#....#....#.##.##..##...##...#####." /* b */, "...........###.#....#....#...#.###." /* c */,
  "....#....#.##.##..###...##...#.####" /* d */, "...........###.#...#######.....###." /* e */,
  "..##..#..#.#...###...#....#....#..." /* f */, "......#####...##...#.####....#.###." /* g */,
  "#....#....#.##.##..##...##...##...#" /* h */, "..#........##....#....#....#...###." /* i */,
  "...#.........##....#....#.#..#..##." /* j */, ".#....#....#..#.#.#..##...#.#..#..#" /* k */,
  ".##....#....#....#....#....#...###." /* l */, "..........##.#.#.#.##.#.##...##...#" /* m */,
  "..........#.##.##..##...##...##...#" /* n */, "...........###.#...##...##...#.###." /* o */,
  "..........####.#...#####.#....#...." /* p */, "...........#####...#.####....#....#" /* q */,
  "..........#.##.##..##....#....#...." /* r */, "...........#####.....###.....#####." /* s */,
  ".#....#...###...#....#....#..#..##." /* t */, "..........#...##...##...##..##.##.#" /* u */,
  "..........#...##...##...#.#.#...#.." /* v */, "..........#...##...##.#.##.#.#.#.#." /* w */,
  "..........#...#.#.#...#...#.#.#...#" /* x */, "..........#...##...#.####....#.###." /* y */,
  "..........#####...#...#...#...#####" /* z */, "...##..#....#...#.....#....#.....##" /* { */,
  "..#....#....#....#....#....#....#.." /* | */, "##.....#....#.....#...#....#...##.." /* } */,
  "...........#...#.#.#...#..........." /* ~ */,
}};
// clang-format on

bool glyphBit(char ch, int row, int col) {
  const int index = (ch >= 32 && ch <= 126) ? ch - 32 : '?' - 32;
  return kGlyphs[static_cast<std::size_t>(index)][row * 5 + col] == '#';
}

std::uint8_t channel(double a, double b, double t) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(a + (b - a) * t, 0.0, 255.0)));
}

}  // namespace

Rgb mix(Rgb a, Rgb b, double t) {
  return {channel(a.r, b.r, t), channel(a.g, b.g, t), channel(a.b, b.b, t)};
}

Image::Image(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": expected 1..16384 pixels each way");
  }
  pixels_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < pixels_.size(); i += 3) {
    pixels_[i] = background.r;
    pixels_[i + 1] = background.g;
    pixels_[i + 2] = background.b;
  }
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
  return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || !(alpha > 0.0)) return;
  alpha = std::min(alpha, 1.0);
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
  pixels_[i] = channel(pixels_[i], c.r, alpha);
  pixels_[i + 1] = channel(pixels_[i + 1], c.g, alpha);
  pixels_[i + 2] = channel(pixels_[i + 2], c.b, alpha);
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, double width) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Keep far-off points (a plot clipped by its caller never has them) from making a huge loop.
  const double limit = 4.0 * std::max(width_, height_);
  if (std::abs(x0) > limit || std::abs(x1) > limit || std::abs(y0) > limit || std::abs(y1) > limit) return;
  const double r = 0.5 * width;
  const double dx = x1 - x0, dy = y1 - y0;
  const double len2 = dx * dx + dy * dy;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - r - 1)), xb = static_cast<int>(std::ceil(std::max(x0, x1) + r + 1));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - r - 1)), yb = static_cast<int>(std::ceil(std::max(y0, y1) + r + 1));
  const bool by_column = std::abs(dx) >= std::abs(dy);
  // Walk along the major axis; on each row or column only the few pixels near the segment.
  const int from = by_column ? std::max(xa, 0) : std::max(ya, 0);
  const int to = by_column ? std::min(xb, width_ - 1) : std::min(yb, height_ - 1);
  for (int u = from; u <= to; ++u) {
    const double uc = u + 0.5;
    double centre;  // where the segment's centre line crosses this row or column (clamped)
    if (by_column) {
      centre = dx == 0.0 ? y0 : y0 + dy * std::clamp((uc - x0) / dx, 0.0, 1.0);
    } else {
      centre = dy == 0.0 ? x0 : x0 + dx * std::clamp((uc - y0) / dy, 0.0, 1.0);
    }
    const double slope = by_column ? (dx == 0.0 ? 0.0 : std::abs(dy / dx)) : (dy == 0.0 ? 0.0 : std::abs(dx / dy));
    const double half = (r + 1.5) * std::sqrt(1.0 + slope * slope);
    const int va = static_cast<int>(std::floor(centre - half)), vb = static_cast<int>(std::ceil(centre + half));
    for (int v = va; v <= vb; ++v) {
      const int x = by_column ? u : v, y = by_column ? v : u;
      const double px = x + 0.5, py = y + 0.5;
      const double t = len2 > 0.0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
      blend(x, y, c, r + 0.5 - std::sqrt(ex * ex + ey * ey));
    }
  }
}

void Image::dashedLine(double x0, double y0, double x1, double y1, Rgb c, double width, double on, double off) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  if (!(length > 0.0) || !std::isfinite(length) || !(on > 0.0) || !(off >= 0.0)) return;
  const double ux = (x1 - x0) / length, uy = (y1 - y0) / length;
  for (double s = 0.0; s < length; s += on + off) {
    const double e = std::min(s + on, length);
    line(x0 + ux * s, y0 + uy * s, x0 + ux * e, y0 + uy * e, c, width);
  }
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, std::min(y0, y1)); y <= std::min(height_ - 1, std::max(y0, y1)); ++y) {
    for (int x = std::max(0, std::min(x0, x1)); x <= std::min(width_ - 1, std::max(x0, x1)); ++x) blend(x, y, c, 1.0);
  }
}

void Image::fillCircle(double cx, double cy, double radius, Rgb c, double alpha) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius > 0.0) || radius > 4.0 * std::max(width_, height_)) return;
  for (int y = static_cast<int>(std::floor(cy - radius - 1)); y <= static_cast<int>(std::ceil(cy + radius + 1)); ++y) {
    if (y < 0 || y >= height_) continue;
    for (int x = static_cast<int>(std::floor(cx - radius - 1)); x <= static_cast<int>(std::ceil(cx + radius + 1)); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      blend(x, y, c, alpha * std::clamp(radius + 0.5 - d, 0.0, 1.0));
    }
  }
}

void Image::fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double alpha) {
  const double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  if (!std::isfinite(area) || std::abs(area) < 1e-12) return;
  const double limit = 4.0 * std::max(width_, height_);
  for (double v : {x0, y0, x1, y1, x2, y2}) {
    if (std::abs(v) > limit) return;
  }
  const int xa = std::max(0, static_cast<int>(std::floor(std::min({x0, x1, x2}))));
  const int xb = std::min(width_ - 1, static_cast<int>(std::ceil(std::max({x0, x1, x2}))));
  const int ya = std::max(0, static_cast<int>(std::floor(std::min({y0, y1, y2}))));
  const int yb = std::min(height_ - 1, static_cast<int>(std::ceil(std::max({y0, y1, y2}))));
  for (int y = ya; y <= yb; ++y) {
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) / area;
      const double w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) / area;
      if (w0 >= 0.0 && w1 >= 0.0 && w0 + w1 <= 1.0) blend(x, y, c, alpha);
    }
  }
}

void Image::text(int x, int y, const std::string& s, Rgb c, int scale, Align align) {
  const int w = textWidth(s, scale);
  if (align == Align::kCentre) x -= w / 2;
  if (align == Align::kRight) x -= w;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int ox = x + static_cast<int>(k) * 6 * scale;
    for (int row = 0; row < 7; ++row) {
      for (int col = 0; col < 5; ++col) {
        if (glyphBit(s[k], row, col)) fillRect(ox + col * scale, y + row * scale, ox + (col + 1) * scale - 1, y + (row + 1) * scale - 1, c);
      }
    }
  }
}

void Image::textVertical(int x, int y, const std::string& s, Rgb c, int scale) {
  const int w = textWidth(s, scale);
  const int y_start = y + w / 2;  // first character at the bottom
  for (std::size_t k = 0; k < s.size(); ++k) {
    const int oy = y_start - static_cast<int>(k) * 6 * scale;
    for (int row = 0; row < 7; ++row) {
      for (int col = 0; col < 5; ++col) {
        if (!glyphBit(s[k], row, col)) continue;
        // Turned counter-clockwise: glyph column → up, glyph row → right.
        const int px = x + row * scale, py = oy - (col + 1) * scale;
        fillRect(px, py, px + scale - 1, py + scale - 1, c);
      }
    }
  }
}

void Image::writePng(const std::string& path) const {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width_);
  image.height = static_cast<png_uint_32>(height_);
  image.format = PNG_FORMAT_RGB;
  if (png_image_write_to_file(&image, path.c_str(), 0, pixels_.data(), width_ * 3, nullptr) == 0) {
    const std::string why = image.message;
    png_image_free(&image);
    throw InputError(path + ": cannot write PNG (" + why + ")");
  }
}

Image Image::readPng(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) {
    const std::string why = image.message;
    png_image_free(&image);
    throw InputError(path + ": not a readable PNG (" + why + ")");
  }
  image.format = PNG_FORMAT_RGB;
  Image out(static_cast<int>(image.width), static_cast<int>(image.height));
  if (png_image_finish_read(&image, nullptr, out.pixels_.data(), out.width_ * 3, nullptr) == 0) {
    const std::string why = image.message;
    png_image_free(&image);
    throw InputError(path + ": not a readable PNG (" + why + ")");
  }
  return out;
}

}  // namespace irk
