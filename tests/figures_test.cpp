// The drawing behind `irk run`'s figures: PNG round trip, anti-aliased lines where they belong,
// text, 1-2-5 ticks, decimation that keeps spikes, and the figures of a real run.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "irk/scenario/chart.hpp"
#include "irk/scenario/figures.hpp"
#include "irk/errors.hpp"
#include "irk/scenario/raster.hpp"
#include "robots.hpp"
#include "support/test_support.hpp"

namespace irk::apps {
namespace {

namespace fs = std::filesystem;

bool isWhite(Rgb c) { return c.r == 255 && c.g == 255 && c.b == 255; }

int inkedPixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) n += isWhite(image.at(x, y)) ? 0 : 1;
  }
  return n;
}

TEST(Raster, PngRoundTripKeepsEveryPixel) {
  Image image(37, 23, {10, 20, 30});
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 37; ++x) image.blend(x, y, {static_cast<std::uint8_t>(7 * x), static_cast<std::uint8_t>(11 * y), 200}, (x + y) % 3 / 2.0);
  }
  const std::string path = (fs::temp_directory_path() / "irk_raster_roundtrip.png").string();
  image.writePng(path);
  const Image back = Image::readPng(path);
  ASSERT_EQ(back.width(), 37);
  ASSERT_EQ(back.height(), 23);
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 37; ++x) {
      ASSERT_EQ(back.at(x, y).r, image.at(x, y).r);
      ASSERT_EQ(back.at(x, y).g, image.at(x, y).g);
      ASSERT_EQ(back.at(x, y).b, image.at(x, y).b);
    }
  }
  fs::remove(path);
}

TEST(Raster, SvgHoldsTheSameDrawingAsVectors) {
  Image image(120, 80);
  image.line(10, 10, 110, 70, {200, 0, 0}, 2.0);
  image.text(10, 40, "clearance \xc3\xa9 \xff", {0, 0, 0}, 2);  // UTF-8, and a byte that is not
  const fs::path path = fs::temp_directory_path() / "irk_raster.svg";
  image.writeSvg(path.string());
  std::ifstream in(path);
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("viewBox=\"0 0 120 80\""), std::string::npos);
  EXPECT_NE(svg.find("<path"), std::string::npos);
  EXPECT_NE(svg.find("rgb(78.431373%,0%,0%)"), std::string::npos);  // the red line
  fs::remove(path);
  EXPECT_THROW(image.writeSvg("/nonexistent-folder/x.svg"), InputError);
  // The text inked pixels (the invalid byte drew as '?', and the drawing stayed usable after it).
  EXPECT_GT(inkedPixels(image, 10, 40, 110, 55), 40);
  image.line(0, 79.5, 119, 79.5, {0, 0, 0}, 1.0);
  EXPECT_EQ(image.at(60, 79).r, 0);
}

TEST(Raster, BadPathsAndSizesAreInputErrors) {
  Image image(4, 4);
  EXPECT_THROW(image.writePng("/nonexistent-folder/x.png"), InputError);
  EXPECT_THROW(Image::readPng("/nonexistent-folder/x.png"), InputError);
  EXPECT_THROW(Image(0, 10), InputError);
  EXPECT_THROW(Image(10, 100000), InputError);
}

TEST(Raster, ThickLineCoversItsWidthAndNothingFar) {
  Image image(100, 60);
  image.line(10, 30, 90, 30, {0, 0, 0}, 4.0);
  // Full ink on the centre row, none 5 px away, none beyond the round caps.
  for (int x = 12; x <= 88; ++x) EXPECT_EQ(image.at(x, 29).r, 0) << x;
  EXPECT_EQ(inkedPixels(image, 0, 0, 99, 25), 0);
  EXPECT_EQ(inkedPixels(image, 0, 35, 99, 59), 0);
  EXPECT_EQ(inkedPixels(image, 95, 0, 99, 59), 0);
  // A steep diagonal: every row it crosses has ink near x = y.
  Image d(60, 60);
  d.line(5, 5, 55, 55, {0, 0, 0}, 1.0);
  for (int y = 8; y <= 52; ++y) EXPECT_GT(inkedPixels(d, y - 1, y, y + 1, y), 0) << y;
  // A non-finite end point draws nothing; a far-off one draws the part inside the image (cut off
  // first: no hang, no overflow).
  Image e(10, 10);
  e.line(0, 0, std::numeric_limits<double>::quiet_NaN(), 5, {0, 0, 0}, 2.0);
  EXPECT_EQ(inkedPixels(e, 0, 0, 9, 9), 0);
  e.line(0, 0.5, 1e300, 0.5, {0, 0, 0}, 1.0);
  EXPECT_EQ(inkedPixels(e, 0, 2, 9, 9), 0);
  EXPECT_EQ(inkedPixels(e, 1, 0, 9, 0), 9);
}

TEST(Raster, TextInksInsideItsBox) {
  Image image(200, 40);
  image.text(10, 10, "irk 0.2", {0, 0, 0}, 2);
  const int w = Image::textWidth("irk 0.2", 2), h = Image::textHeight(2);
  EXPECT_GT(inkedPixels(image, 10, 10, 10 + w, 10 + h), 40);
  EXPECT_EQ(inkedPixels(image, 0, 0, 199, 9), 0);
  EXPECT_EQ(inkedPixels(image, 11 + w, 0, 199, 39), 0);
  EXPECT_EQ(inkedPixels(image, 0, 11 + h, 199, 39), 0);
}

TEST(Chart, TicksAreOneTwoFiveStepsInsideTheRange) {
  const std::vector<double> t = niceTicks(-0.013, 0.087, 5);
  ASSERT_GE(t.size(), 3u);
  const double step = t[1] - t[0];
  EXPECT_NEAR(step, 0.02, 1e-15);
  for (double v : t) {
    EXPECT_GE(v, -0.013);
    EXPECT_LE(v, 0.087);
  }
  EXPECT_EQ(tickLabel(0.04, 0.02), "0.04");
  EXPECT_EQ(tickLabel(3.0, 1.0), "3");
  EXPECT_TRUE(niceTicks(1.0, 1.0, 5).empty());
  EXPECT_TRUE(niceTicks(0.0, std::numeric_limits<double>::infinity(), 5).empty());
}

TEST(Chart, DecimationKeepsSpikesAndBreaks) {
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) {
    x.push_back(i);
    y.push_back(i == 54321 ? 10.0 : (i == 70000 ? std::numeric_limits<double>::quiet_NaN() : std::sin(i * 1e-3)));
  }
  decimate(x, y, 1000);
  EXPECT_LE(x.size(), 1100u);
  double top = 0.0;
  bool broken = false;
  for (double v : y) top = std::isfinite(v) ? std::max(top, v) : top, broken = broken || !std::isfinite(v);
  EXPECT_EQ(top, 10.0);
  EXPECT_TRUE(broken);
  for (std::size_t i = 1; i < x.size(); ++i) EXPECT_LE(x[i - 1], x[i]);
}

TEST(Figures, PlanarArmsGetAStroboscopeAndTheSevenJointArmDoesNot) {
  const RobotModel planar = RobotModel::fromUrdfFile(test::projectDir() + "/robots/planar4/planar4.urdf");
  EXPECT_TRUE(isPlanar(planar, Eigen::VectorXd::Constant(4, 0.3)));
  const RobotModel arm = test::loadIrk7();
  EXPECT_FALSE(isPlanar(arm, test::irk7SampleQ()));
}

}  // namespace
}  // namespace irk::apps
