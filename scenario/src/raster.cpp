#include "irk/scenario/raster.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "irk/errors.hpp"

namespace irk {
namespace {

constexpr int kMaxSide = 16384;
constexpr const char* kFontFamily = "sans-serif";  // fontconfig picks the installed face (DejaVu Sans on Debian)

double fontSize(int scale) { return 7.0 * scale; }

void setColour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// `s` with every byte that does not start or continue a valid UTF-8 sequence replaced by '?'
// (cairo refuses invalid UTF-8, and a name from a file may hold any bytes).
std::string validUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xe ? 3 : (b >> 3) == 0x1e ? 4 : 0;
    bool ok = n != 0 && i + n <= s.size() && (n != 1 || b >= 0x20);
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    if (ok && n == 2) ok = b >= 0xc2;                                        // no overlong form
    if (ok && n == 3) ok = !(b == 0xe0 && static_cast<unsigned char>(s[i + 1]) < 0xa0) &&
                           !(b == 0xed && static_cast<unsigned char>(s[i + 1]) >= 0xa0);  // no surrogates
    if (ok && n == 4) ok = b <= 0xf4 && !(b == 0xf0 && static_cast<unsigned char>(s[i + 1]) < 0x90) &&
                           !(b == 0xf4 && static_cast<unsigned char>(s[i + 1]) >= 0x90);
    if (ok) {
      out.append(s, i, n);
      i += n;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

void selectFont(cairo_t* cr, int scale) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, fontSize(std::max(1, scale)));
}

// Cuts the segment to the rectangle [lo, hi]² (Liang-Barsky); false when nothing is left.
bool clip(double& x0, double& y0, double& x1, double& y1, double xlo, double ylo, double xhi, double yhi) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {x0 - xlo, xhi - x0, y0 - ylo, yhi - y0};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
    } else {
      const double t = q[k] / p[k];
      if (p[k] < 0.0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      if (t0 > t1) return false;
    }
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy;
  x1 = x0 + t1 * dx, y1 = y0 + t1 * dy, x0 = ax, y0 = ay;
  return true;
}

std::uint8_t channel(double a, double b, double t) {
  return static_cast<std::uint8_t>(std::lround(a + (b - a) * std::clamp(t, 0.0, 1.0)));
}

}  // namespace

Rgb mix(Rgb a, Rgb b, double t) { return {channel(a.r, b.r, t), channel(a.g, b.g, t), channel(a.b, b.b, t)}; }

struct Image::Impl {
  cairo_surface_t* recording = nullptr;
  cairo_t* cr = nullptr;
  mutable cairo_surface_t* raster = nullptr;  // the drawing rasterised, made when read
  ~Impl() {
    if (raster) cairo_surface_destroy(raster);
    if (cr) cairo_destroy(cr);
    if (recording) cairo_surface_destroy(recording);
  }
  void changed() {
    if (raster) cairo_surface_destroy(raster);
    raster = nullptr;
  }
  cairo_surface_t* rasterised(int width, int height) const {
    if (!raster) {
      raster = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
      cairo_t* c = cairo_create(raster);
      cairo_set_source_surface(c, recording, 0, 0);
      cairo_paint(c);
      cairo_destroy(c);
      cairo_surface_flush(raster);
    }
    return raster;
  }
};

Image::Image(int width, int height, Rgb background) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide) {
    throw InputError("image: expected a size in 1.." + std::to_string(kMaxSide) + ", got " + std::to_string(width) +
                     " x " + std::to_string(height));
  }
  const cairo_rectangle_t extents{0.0, 0.0, static_cast<double>(width), static_cast<double>(height)};
  impl_->recording = cairo_recording_surface_create(CAIRO_CONTENT_COLOR, &extents);
  impl_->cr = cairo_create(impl_->recording);
  setColour(impl_->cr, background);
  cairo_paint(impl_->cr);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
}

Image::~Image() = default;
Image::Image(Image&&) noexcept = default;
Image& Image::operator=(Image&&) noexcept = default;

Rgb Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  cairo_surface_t* s = impl_->rasterised(width_, height_);
  const unsigned char* row = cairo_image_surface_get_data(s) + static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(s);
  std::uint32_t pixel;
  std::copy(row + 4 * x, row + 4 * x + 4, reinterpret_cast<unsigned char*>(&pixel));
  return {static_cast<std::uint8_t>(pixel >> 16), static_cast<std::uint8_t>(pixel >> 8), static_cast<std::uint8_t>(pixel)};
}

void Image::blend(int x, int y, Rgb c, double alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || !(alpha > 0.0)) return;
  setColour(impl_->cr, c, std::min(alpha, 1.0));
  cairo_rectangle(impl_->cr, x, y, 1, 1);
  cairo_fill(impl_->cr);
  impl_->changed();
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c, double width) {
  dashedLine(x0, y0, x1, y1, c, width, 0.0, 0.0);
}

void Image::dashedLine(double x0, double y0, double x1, double y1, Rgb c, double width, double on, double off) {
  if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1) && width > 0.0)) return;
  // Cut far-off ends first (cairo's fixed-point coordinates do not reach them), keeping the dash
  // phase where the cut starts.
  const double margin = width + 2.0, full = std::hypot(x1 - x0, y1 - y0);
  const double sx = x0, sy = y0;
  if (!clip(x0, y0, x1, y1, -margin, -margin, width_ + margin, height_ + margin)) return;
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  setColour(cr, c);
  cairo_set_line_width(cr, width);
  if (on > 0.0 && off > 0.0) {
    const double dashes[2] = {on, off};
    cairo_set_dash(cr, dashes, 2, full > 0.0 ? std::fmod(std::hypot(x0 - sx, y0 - sy), on + off) : 0.0);
  }
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
  cairo_restore(cr);
  impl_->changed();
}

void Image::polyline(const std::vector<double>& xs, const std::vector<double>& ys, Rgb c, double width, double on,
                     double off, double left, double top, double right, double bottom) {
  if (!(width > 0.0)) return;
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  cairo_new_path(cr);
  const double margin = width + 2.0;
  bool open = false;  // whether the path's current point is the end of the last segment drawn
  double end_x = 0.0, end_y = 0.0;
  for (std::size_t i = 1; i < std::min(xs.size(), ys.size()); ++i) {
    double x0 = xs[i - 1], y0 = ys[i - 1], x1 = xs[i], y1 = ys[i];
    if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1)) ||
        !clip(x0, y0, x1, y1, left - margin, top - margin, right + margin, bottom + margin)) {
      open = false;
      continue;
    }
    if (!open || x0 != end_x || y0 != end_y) cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    open = true, end_x = x1, end_y = y1;
  }
  setColour(cr, c);
  cairo_set_line_width(cr, width);
  if (on > 0.0 && off > 0.0) {
    const double dashes[2] = {on, off};
    cairo_set_dash(cr, dashes, 2, 0.0);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  impl_->changed();
}

void Image::fillRect(int x0, int y0, int x1, int y1, Rgb c) {
  if (x1 < x0 || y1 < y0) return;
  setColour(impl_->cr, c);
  cairo_rectangle(impl_->cr, x0, y0, static_cast<double>(x1) - x0 + 1, static_cast<double>(y1) - y0 + 1);
  cairo_fill(impl_->cr);
  impl_->changed();
}

void Image::fillCircle(double cx, double cy, double radius, Rgb c, double alpha) {
  if (!(std::isfinite(cx) && std::isfinite(cy) && radius > 0.0 && radius < 4.0 * kMaxSide)) return;
  if (cx < -radius || cy < -radius || cx > width_ + radius || cy > height_ + radius) return;
  setColour(impl_->cr, c, std::clamp(alpha, 0.0, 1.0));
  cairo_new_path(impl_->cr);
  cairo_arc(impl_->cr, cx, cy, radius, 0.0, 2.0 * M_PI);
  cairo_fill(impl_->cr);
  impl_->changed();
}

void Image::fillTriangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double alpha) {
  const double limit = 4.0 * kMaxSide;
  for (double v : {x0, y0, x1, y1, x2, y2}) {
    if (!(std::abs(v) < limit)) return;
  }
  setColour(impl_->cr, c, std::clamp(alpha, 0.0, 1.0));
  cairo_move_to(impl_->cr, x0, y0);
  cairo_line_to(impl_->cr, x1, y1);
  cairo_line_to(impl_->cr, x2, y2);
  cairo_close_path(impl_->cr);
  cairo_fill(impl_->cr);
  impl_->changed();
}

int Image::textWidth(const std::string& s, int scale) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1);
  cairo_t* cr = cairo_create(surface);
  selectFont(cr, scale);
  cairo_text_extents_t e;
  cairo_text_extents(cr, validUtf8(s).c_str(), &e);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  return static_cast<int>(std::ceil(e.x_advance));
}

void Image::text(int x, int y, const std::string& s, Rgb c, int scale, Align align) {
  const std::string t = validUtf8(s);
  const int w = align == Align::kLeft ? 0 : textWidth(t, scale);  // measured only where it places the text
  const double left = align == Align::kLeft ? x : align == Align::kCentre ? x - w / 2.0 : x - w;
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  selectFont(cr, scale);
  setColour(cr, c);
  // The top of the tallest letters at y: the baseline 0.78 of the size below it.
  cairo_move_to(cr, left, y + 0.78 * fontSize(std::max(1, scale)));
  cairo_show_text(cr, t.c_str());
  cairo_restore(cr);
  impl_->changed();
}

void Image::textVertical(int x, int y, const std::string& s, Rgb c, int scale) {
  const std::string t = validUtf8(s);
  const int w = textWidth(t, scale);
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_translate(cr, x, y + w / 2.0);
  cairo_rotate(cr, -M_PI / 2.0);
  selectFont(cr, scale);
  setColour(cr, c);
  cairo_move_to(cr, 0.0, 0.78 * fontSize(std::max(1, scale)));
  cairo_show_text(cr, t.c_str());
  cairo_restore(cr);
  impl_->changed();
}

void Image::writePng(const std::string& path) const {
  const cairo_status_t status = cairo_surface_write_to_png(impl_->rasterised(width_, height_), path.c_str());
  if (status != CAIRO_STATUS_SUCCESS) throw InputError(path + ": cannot write the PNG (" + cairo_status_to_string(status) + ")");
}

void Image::writeSvg(const std::string& path) const {
  cairo_surface_t* svg = cairo_svg_surface_create(path.c_str(), width_, height_);
  cairo_t* c = cairo_create(svg);
  cairo_set_source_surface(c, impl_->recording, 0, 0);
  cairo_paint(c);
  cairo_destroy(c);
  cairo_surface_finish(svg);
  const cairo_status_t status = cairo_surface_status(svg);
  cairo_surface_destroy(svg);
  if (status != CAIRO_STATUS_SUCCESS) throw InputError(path + ": cannot write the SVG (" + cairo_status_to_string(status) + ")");
}

Image Image::readPng(const std::string& path) {
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  const cairo_status_t status = cairo_surface_status(png);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(png);
    throw InputError(path + ": not a readable PNG (" + cairo_status_to_string(status) + ")");
  }
  const int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
  if (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide) {
    cairo_surface_destroy(png);
    throw InputError(path + ": a PNG of " + std::to_string(w) + " x " + std::to_string(h) + " pixels is too large");
  }
  Image image(w, h);
  cairo_set_source_surface(image.impl_->cr, png, 0, 0);
  cairo_paint(image.impl_->cr);
  cairo_surface_destroy(png);
  image.impl_->changed();
  return image;
}

}  // namespace irk
