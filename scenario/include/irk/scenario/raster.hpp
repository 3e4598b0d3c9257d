#pragma once
// A drawing of the figures, through cairo: anti-aliased lines and shapes and real fonts
// (fontconfig's sans-serif), written as PNG or as SVG (the same drawing: it is recorded once and
// replayed onto either). Pixels read back (at) are those of the PNG.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace irk {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Mixes `a` toward `b` by t in [0, 1].
Rgb mix(Rgb a, Rgb b, double t);

enum class Align { kLeft, kCentre, kRight };

class Image {
 public:
  /// @throws InputError unless 0 < width, height <= 16384.
  Image(int width, int height, Rgb background = {255, 255, 255});
  ~Image();
  Image(Image&&) noexcept;
  Image& operator=(Image&&) noexcept;

  int width() const { return width_; }
  int height() const { return height_; }
  /// The pixel (x, y) of the drawing rasterised (black outside the image).
  Rgb at(int x, int y) const;

  /// Blends `c` into pixel (x, y) with coverage alpha in [0, 1]; outside the image does nothing.
  void blend(int x, int y, Rgb c, double alpha);
  /// Segment of `width` pixels between two points (pixel centres at integer + 0.5), round caps.
  /// Non-finite end points draw nothing; the part outside the image is cut off first.
  void line(double x0, double y0, double x1, double y1, Rgb c, double width = 1.0);
  /// The same, in dashes of `on` pixels separated by `off` pixels.
  void dashedLine(double x0, double y0, double x1, double y1, Rgb c, double width, double on, double off);
  /// A curve through (xs[i], ys[i]) as one path (dashes of `on` px separated by `off` px run along
  /// it; 0: solid), cut to the rectangle [left, right] x [top, bottom]; a non-finite point breaks it.
  void polyline(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, double width, double on,
                double off, double left, double top, double right, double bottom);
  /// The pixels x0..x1, y0..y1 (inclusive).
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  void fillCircle(double cx, double cy, double radius, Rgb c, double alpha = 1.0);
  void fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double alpha);
  /// Text of size `scale` (7 scale pixels a line); (x, y) is the top of the text, placed left,
  /// centred or right of x. Bytes that are not UTF-8 draw as '?'.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 2, Align align = Align::kLeft);
  /// The same, turned 90 degrees counter-clockwise (reads bottom to top); (x, y) is its left, centre.
  void textVertical(int x, int y, const std::string& s, Rgb c, int scale = 2);
  /// The width of `s` in pixels, as text() draws it.
  static int textWidth(const std::string& s, int scale = 2);
  static int textHeight(int scale = 2) { return 7 * scale; }

  /// @throws InputError naming the path when it cannot be written.
  void writePng(const std::string& path) const;
  /// The same drawing as SVG (vector paths, text as glyph outlines).
  /// @throws InputError naming the path when it cannot be written.
  void writeSvg(const std::string& path) const;
  /// @throws InputError naming the path when it is not a readable PNG.
  static Image readPng(const std::string& path);

 private:
  struct Impl;  // cairo's recording surface and context, and the rasterised copy (raster.cpp)
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
};

}  // namespace irk
