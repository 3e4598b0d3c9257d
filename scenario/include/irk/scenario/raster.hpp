#pragma once
// A small RGB raster with anti-aliased thick lines, filled shapes and a built-in 5x7 bitmap font,
// written as PNG through libpng. Enough for the plots of `irk run`; not a general graphics library.

#include <cstdint>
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

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb at(int x, int y) const;

  /// Blends `c` into pixel (x, y) with coverage alpha in [0, 1]; outside the image does nothing.
  void blend(int x, int y, Rgb c, double alpha);
  /// Segment of `width` pixels between two points (pixel centres at integer + 0.5), round caps.
  /// Non-finite end points draw nothing.
  void line(double x0, double y0, double x1, double y1, Rgb c, double width = 1.0);
  /// The same, in dashes of `on` pixels separated by `off` pixels.
  void dashedLine(double x0, double y0, double x1, double y1, Rgb c, double width, double on, double off);
  void fillRect(int x0, int y0, int x1, int y1, Rgb c);
  void fillCircle(double cx, double cy, double radius, Rgb c, double alpha = 1.0);
  void fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double alpha);
  /// Text in the built-in 5x7 font magnified `scale` times; (x, y) is the top of the text, placed
  /// left, centred or right of x. Characters outside printable ASCII draw as '?'.
  void text(int x, int y, const std::string& s, Rgb c, int scale = 2, Align align = Align::kLeft);
  /// The same, turned 90 degrees counter-clockwise (reads bottom to top); (x, y) is its left, centre.
  void textVertical(int x, int y, const std::string& s, Rgb c, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2) { return static_cast<int>(s.size()) * 6 * scale; }
  static int textHeight(int scale = 2) { return 7 * scale; }

  /// @throws InputError naming the path when it cannot be written.
  void writePng(const std::string& path) const;
  /// @throws InputError naming the path when it is not a readable PNG.
  static Image readPng(const std::string& path);

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;  // RGB, row-major
};

}  // namespace irk
