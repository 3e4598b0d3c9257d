#include "irk/scenario/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace irk {
namespace {

constexpr Rgb kInk{30, 30, 30};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kFrame{120, 120, 120};
constexpr int kLeft = 110, kRight = 30, kTitle = 34, kLegendRow = 22, kBottom = 56, kGap = 14;


void dataRange(const std::vector<const std::vector<double>*>& values, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto* v : values) {
    for (double a : *v) {
      if (std::isfinite(a)) lo = std::min(lo, a), hi = std::max(hi, a);
    }
  }
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = std::abs(hi) > 0.0 ? 0.1 * std::abs(hi) : 1.0;
    lo -= pad, hi += pad;
  }
}

struct Legend {
  std::vector<std::pair<std::string, Rgb>> entries;
  std::vector<const Series*> series;  // the first series of each entry (its line pattern)
  void add(const Series& s) {
    if (s.label.empty()) return;
    for (const auto& e : entries) {
      if (e.first == s.label) return;
    }
    entries.emplace_back(s.label, s.color);
    series.push_back(&s);
  }
  const Series* seriesOf(const std::string& label) const {
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (entries[k].first == label) return series[k];
    }
    return nullptr;
  }
};

}  // namespace

void decimate(std::vector<double>& x, std::vector<double>& y, std::size_t max_points) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= max_points || max_points < 4) return;
  const std::size_t bucket = (2 * n + max_points - 1) / max_points;
  std::vector<double> xo, yo;
  xo.reserve(max_points + 2), yo.reserve(max_points + 2);
  for (std::size_t start = 0; start < n; start += bucket) {
    const std::size_t end = std::min(n, start + bucket);
    std::size_t lo = start, hi = start;
    bool broken = false;
    for (std::size_t i = start; i < end; ++i) {
      if (!std::isfinite(y[i])) { broken = true; continue; }
      if (!std::isfinite(y[lo]) || y[i] < y[lo]) lo = i;
      if (!std::isfinite(y[hi]) || y[i] > y[hi]) hi = i;
    }
    const std::size_t first = std::min(lo, hi), second = std::max(lo, hi);
    if (std::isfinite(y[first])) xo.push_back(x[first]), yo.push_back(y[first]);
    if (second != first && std::isfinite(y[second])) xo.push_back(x[second]), yo.push_back(y[second]);
    if (broken) xo.push_back(x[end - 1]), yo.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  x.swap(xo), y.swap(yo);
}

std::vector<double> niceTicks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || count < 1) return ticks;
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

std::string tickLabel(double value, double step) {
  char buffer[64];
  const double a = std::max(std::abs(value), std::abs(step));
  if (a >= 1e5 || (a > 0.0 && a < 1e-4)) {
    std::snprintf(buffer, sizeof buffer, "%.2g", value);
  } else {
    const int decimals = step > 0.0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 2;
    std::snprintf(buffer, sizeof buffer, "%.*f", std::min(decimals, 6), value);
  }
  return buffer;
}

void methodPattern(std::size_t k, Series& s) {
  static const double patterns[][2] = {{0, 0}, {16, 7}, {5, 5}, {24, 5}, {2, 5}, {10, 10}, {30, 10}, {8, 3}};
  const std::size_t n = sizeof patterns / sizeof patterns[0];
  s.dash_on = patterns[k % n][0];
  s.dash_off = patterns[k % n][1];
  s.width = std::max(1.2, 2.8 - 0.35 * static_cast<double>(k));
}

namespace {
}  // namespace

Image renderChart(const Chart& chart) {
  Legend legend;
  for (const Panel& p : chart.panels) {
    for (const Series& s : p.series) legend.add(s);
  }
  // Legend rows, as many as the entries need across the width.
  std::vector<std::vector<std::pair<std::string, Rgb>>> rows(1);
  int used = kLeft;
  for (const auto& e : legend.entries) {
    const int w = 40 + Image::textWidth(e.first) + 24;
    if (used + w > chart.width - kRight && !rows.back().empty()) rows.emplace_back(), used = kLeft;
    rows.back().push_back(e);
    used += w;
  }
  const int legend_height = legend.entries.empty() ? 0 : static_cast<int>(rows.size()) * kLegendRow;
  const int panels = std::max<int>(1, static_cast<int>(chart.panels.size()));
  const int top = kTitle + legend_height + 8;
  const int height = top + panels * chart.panel_height + (panels - 1) * kGap + kBottom;
  Image image(chart.width, height);
  image.text(chart.width / 2, 10, chart.title, kInk, 2, Align::kCentre);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    int x = kLeft;
    const int y = kTitle + static_cast<int>(r) * kLegendRow;
    for (const auto& [label, color] : rows[r]) {
      const Series* pattern = legend.seriesOf(label);
      const double on = pattern ? pattern->dash_on : 0.0, off = pattern ? pattern->dash_off : 0.0;
      image.dashedLine(x, y + 7, x + 30, y + 7, color, 3.0, on, off);
      image.text(x + 38, y, label, kInk);
      x += 40 + Image::textWidth(label) + 24;
    }
  }

  // The x range is shared by every panel.
  std::vector<const std::vector<double>*> xs;
  for (const Panel& p : chart.panels) {
    for (const Series& s : p.series) xs.push_back(&s.x);
  }
  double x_lo, x_hi;
  std::vector<double> fixed_xticks;  // fixed ticks stay in view
  for (const auto& t : chart.xticks) fixed_xticks.push_back(t.first);
  xs.push_back(&fixed_xticks);
  dataRange(xs, x_lo, x_hi);
  std::vector<std::pair<double, std::string>> xticks = chart.xticks;
  if (xticks.empty()) {
    const std::vector<double> t = niceTicks(x_lo, x_hi, 8);
    const double step = t.size() > 1 ? t[1] - t[0] : x_hi - x_lo;
    for (double v : t) xticks.emplace_back(v, tickLabel(v, step));
  } else {  // a margin, so that the first and last points' dots are whole
    const double pad = 0.03 * (x_hi - x_lo);
    x_lo -= pad, x_hi += pad;
  }
  const int px0 = kLeft, px1 = chart.width - kRight;

  for (int k = 0; k < static_cast<int>(chart.panels.size()); ++k) {
    const Panel& p = chart.panels[static_cast<std::size_t>(k)];
    const int py0 = top + k * (chart.panel_height + kGap), py1 = py0 + chart.panel_height;
    double y_lo = p.ymin, y_hi = p.ymax;
    if (!(y_lo < y_hi)) {
      std::vector<const std::vector<double>*> ys;
      for (const Series& s : p.series) ys.push_back(&s.y);
      std::vector<double> fixed_ticks;  // fixed ticks stay in view
      for (const auto& t : p.yticks) fixed_ticks.push_back(t.first);
      ys.push_back(&fixed_ticks);
      dataRange(ys, y_lo, y_hi);
      const double pad = 0.06 * (y_hi - y_lo);
      y_lo -= pad, y_hi += pad;
    }
    auto X = [&](double x) { return px0 + (x - x_lo) / (x_hi - x_lo) * (px1 - px0); };
    auto Y = [&](double y) { return py1 - (y - y_lo) / (y_hi - y_lo) * (py1 - py0); };

    std::vector<std::pair<double, std::string>> yticks = p.yticks;
    if (yticks.empty()) {
      const std::vector<double> t = niceTicks(y_lo, y_hi, std::max(2, chart.panel_height / 40));
      const double step = t.size() > 1 ? t[1] - t[0] : y_hi - y_lo;
      for (double v : t) yticks.emplace_back(v, tickLabel(v, step));
    }
    for (const auto& [v, label] : yticks) {
      const double y = Y(v);
      if (y < py0 - 0.5 || y > py1 + 0.5) continue;
      image.line(px0, y, px1, y, kGrid, 1.0);
      image.text(px0 - 8, static_cast<int>(y) - 7, label, kInk, 2, Align::kRight);
    }
    for (const auto& tick : xticks) image.line(X(tick.first), py0, X(tick.first), py1, kGrid, 1.0);
    // Series, clipped to the panel.
    for (const Series& s : p.series) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      std::vector<double> xs(n), ys(n);
      for (std::size_t i = 0; i < n; ++i) xs[i] = X(s.x[i]), ys[i] = std::isfinite(s.y[i]) ? Y(s.y[i]) : s.y[i];
      const double on = s.dashed ? 8.0 : s.dash_on, off = s.dashed ? 6.0 : s.dash_off;
      image.polyline(xs, ys, s.color, s.width, on, off, px0, py0, px1, py1);
      for (std::size_t i = 0; s.marker > 0.0 && i < n; ++i) {
        if (std::isfinite(ys[i]) && ys[i] >= py0 && ys[i] <= py1) image.fillCircle(xs[i], ys[i], s.marker, s.color);
      }
    }
    image.line(px0, py0, px1, py0, kFrame), image.line(px0, py1, px1, py1, kFrame);
    image.line(px0, py0, px0, py1, kFrame), image.line(px1, py0, px1, py1, kFrame);
    // The label up the left side; one longer than the panel goes on two lines (at the space
    // nearest its middle, else smaller), so that neighbouring panels' labels never run together.
    if (Image::textWidth(p.ylabel) <= chart.panel_height) {
      image.textVertical(12, (py0 + py1) / 2, p.ylabel, kInk);
    } else {
      const std::size_t mid = p.ylabel.size() / 2;
      std::size_t cut = std::string::npos;
      for (std::size_t d = 0; d <= mid && cut == std::string::npos; ++d) {
        if (mid + d < p.ylabel.size() && p.ylabel[mid + d] == ' ') cut = mid + d;
        else if (d <= mid && p.ylabel[mid - d] == ' ') cut = mid - d;
      }
      const std::string a = cut == std::string::npos ? p.ylabel : p.ylabel.substr(0, cut);
      const std::string b = cut == std::string::npos ? "" : p.ylabel.substr(cut + 1);
      const int scale = std::max(Image::textWidth(a), Image::textWidth(b)) <= chart.panel_height ? 2 : 1;
      image.textVertical(4, (py0 + py1) / 2, a, kInk, scale);
      if (!b.empty()) image.textVertical(4 + 8 * scale, (py0 + py1) / 2, b, kInk, scale);
    }
    if (!p.note.empty()) image.text(px0 + 8, py0 + 6, p.note, p.note_color);
  }
  const int axis_y = top + panels * chart.panel_height + (panels - 1) * kGap;
  for (const auto& [v, label] : xticks) {
    const double x = px0 + (v - x_lo) / (x_hi - x_lo) * (px1 - px0);
    image.line(x, axis_y, x, axis_y + 5, kFrame);
    image.text(static_cast<int>(x), axis_y + 9, label, kInk, 2, Align::kCentre);
  }
  image.text((px0 + px1) / 2, axis_y + 32, chart.xlabel, kInk, 2, Align::kCentre);
  return image;
}

}  // namespace irk
