// The figure renderer (tools/plot/render.h) and its raster (tools/plot/image.h): where rays hit, which side
// is lit, where the wireframe goes, and that the image does not depend on the thread count.
#include "tools/plot/render.h"

#include "engine/core/error.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

#include <string>

namespace evenmesh::plot {
namespace {

// The unit square [0,1]^2 in the z = 0 plane, two triangles with the diagonal (0,0)-(1,1), counter-clockwise
// seen from +z.
RenderMesh unit_square(bool flipped = false) {
  RenderMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  if (flipped)
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// Head-on from +z, 100 x 100 pixels, margin 0.25: the square spans 100 / 1.5 = 66.67 pixels, from 16.67 to 83.33
// along both axes (no pixel centre lies on its border).
Camera head_on(const RenderMesh& m) {
  ViewOptions v;
  v.azimuth_deg = 0;
  v.elevation_deg = 0;
  v.margin = 0.25;
  return fit_camera(m.positions, v, 100, 100);
}

bool is_background(const Image& img, int x, int y) { return img.at(x, y) == Rgb{255, 255, 255}; }
int luminance(Rgb c) { return (c.r + c.g + c.b) / 3; }

TEST(Render, UnitSquareHeadOnCoversExactlyTheExpectedPixels) {
  const RenderMesh m = unit_square();
  RenderOptions o;
  o.samples = 1;  // pixel centres only: coverage is exact
  o.wireframe = false;
  const Image img = render(m, head_on(m), o);
  ASSERT_EQ(img.width(), 100);
  ASSERT_EQ(img.height(), 100);
  int covered = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      const bool inside = x >= 17 && x <= 82 && y >= 17 && y <= 82;  // centre x + 0.5 in (16.67, 83.33)
      EXPECT_EQ(!is_background(img, x, y), inside) << "pixel " << x << ", " << y;
      covered += !is_background(img, x, y);
    }
  EXPECT_EQ(covered, 66 * 66);
}

TEST(Render, FrontAndBackSidesGetTheirColours) {
  RenderOptions o;
  o.samples = 1;
  o.wireframe = false;
  const RenderMesh front = unit_square(false), back = unit_square(true);
  const Rgb f = render(front, head_on(front), o).at(30, 40);
  const Rgb b = render(back, head_on(back), o).at(30, 40);
  EXPECT_GT(f.b, f.r);  // the cool front colour
  EXPECT_GT(b.r, b.b);  // the warm back colour
  // Facing the headlight, the front is lit brighter than ambient alone.
  EXPECT_GT(f.b, int(0.5 * o.front.b));
}

TEST(Render, WireframeDarkensTheEdgesOnly) {
  const RenderMesh m = unit_square();
  RenderOptions o;
  o.samples = 2;
  o.wire_width = 2;
  const Image img = render(m, head_on(m), o);
  // The diagonal (0,0)-(1,1) projects onto x + y = 100 in pixels; pixel (49, 50) is centred on it.
  EXPECT_LT(luminance(img.at(49, 50)), 90);
  // The border edge x = 16.67 runs through pixel column 16/17.
  EXPECT_LT(luminance(img.at(17, 50)), 150);
  // 20 pixels from the diagonal and 13 from the border: plain surface.
  EXPECT_GT(luminance(img.at(30, 40)), 150);

  // Hiding the diagonal (bit 0 of triangle 0 is edge 0-1, bit 1 edge 1-2, bit 2 edge 2-0): the diagonal is
  // edge 2-0 of triangle 0 and edge 0-1 of triangle 1.
  RenderMesh masked = m;
  masked.edge_mask = {0x3, 0x6};
  const Image no_diagonal = render(masked, head_on(masked), o);
  EXPECT_GT(luminance(no_diagonal.at(49, 50)), 150);
  EXPECT_LT(luminance(no_diagonal.at(17, 50)), 150);
}

// Feature lines: the diagonal marked as a feature (edge 2-0 of triangle 0, edge 0-1 of triangle 1) is drawn in
// the feature colour over the surface, even without the wireframe; elsewhere the surface is unchanged.
TEST(Render, FeatureLinesAreDrawnInTheirColour) {
  RenderMesh m = unit_square();
  RenderOptions o;
  o.samples = 2;
  o.wireframe = false;
  const Image plain = render(m, head_on(m), o);
  m.feature_mask = {0x4, 0x1};
  const Image lined = render(m, head_on(m), o);
  const Rgb on = lined.at(49, 50);
  EXPECT_GT(on.r, 150);
  EXPECT_LT(on.g, 90);
  EXPECT_LT(on.b, 90);
  EXPECT_EQ(lined.at(30, 40), plain.at(30, 40));
  EXPECT_EQ(lined.at(17, 50), plain.at(17, 50));  // the border is no feature
  m.feature_mask = {1};
  EXPECT_THROW((void)render(m, head_on(m), o), InputError);
}

TEST(Render, ValuesAreColouredThroughTheMap) {
  RenderMesh m = unit_square();
  m.values = {1, 1, 1, 1};
  RenderOptions o;
  o.samples = 1;
  o.wireframe = false;
  o.value_low = 0;
  o.value_high = 1;
  const Rgb c = render(m, head_on(m), o).at(40, 40);
  EXPECT_GT(c.r, c.b);  // the top of viridis is yellow
  EXPECT_GT(c.g, c.b);
  m.values = {0, 0, 0, 0};
  const Rgb d = render(m, head_on(m), o).at(40, 40);
  EXPECT_GT(d.b, d.g);  // its bottom is dark purple
}

TEST(Render, SameImageForOneAndTwoThreads) {
  const TriangleSoup sphere = test::icosphere(3);
  RenderMesh m;
  m.positions = sphere.positions;
  m.triangles = sphere.triangles;
  const Camera cam = fit_camera(m.positions, ViewOptions{}, 160, 120);
  RenderOptions o;
  o.samples = 2;
  o.threads = 1;
  const Image one = render(m, cam, o);
  o.threads = 2;
  const Image two = render(m, cam, o);
  EXPECT_TRUE(one == two);
  o.shading = Shading::kSmooth;
  o.threads = 1;
  const Image smooth_one = render(m, cam, o);
  o.threads = 2;
  EXPECT_TRUE(smooth_one == render(m, cam, o));
}

TEST(Render, CameraFitsEveryPointAndRefusesBadViews) {
  const TriangleSoup sphere = test::icosphere(2, 3.0);
  const Camera c = fit_camera(sphere.positions, ViewOptions{}, 200, 100);
  for (const Vec3& p : sphere.positions) {
    const Vec3 d = p - c.center;
    EXPECT_LE(std::abs(d.dot(c.right)) / c.pixel_size, 100.0);
    EXPECT_LE(std::abs(d.dot(c.up)) / c.pixel_size, 50.0);
    EXPECT_LT(d.dot(c.toward_eye), c.depth);  // every point is in front of the ray origins
  }
  EXPECT_NEAR(c.right.cross(c.up).dot(c.toward_eye), 1.0, 1e-12);
  ViewOptions bad;
  bad.front = bad.up;
  EXPECT_THROW((void)fit_camera(sphere.positions, bad, 10, 10), InputError);
  EXPECT_THROW((void)fit_camera({}, ViewOptions{}, 10, 10), InputError);
  ViewOptions top;  // looking straight down the up axis still gives an orthonormal frame
  top.elevation_deg = 90;
  const Camera t = fit_camera(sphere.positions, top, 10, 10);
  EXPECT_NEAR(t.right.norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.up.dot(t.right), 0.0, 1e-12);
}

TEST(Render, RefusesMismatchedArrays) {
  RenderMesh m = unit_square();
  const Camera c = head_on(m);
  m.edge_mask = {1};
  EXPECT_THROW((void)render(m, c, {}), InputError);
  m.edge_mask.clear();
  m.values = {1, 2};
  EXPECT_THROW((void)render(m, c, {}), InputError);
  m.values.clear();
  RenderOptions o;
  o.samples = 0;
  EXPECT_THROW((void)render(m, c, o), InputError);
}

TEST(Image, PngHasTheSignatureAndSize) {
  Image img(7, 5, {10, 20, 30});
  const std::string png = encode_png(img);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR: width and height as big-endian 32-bit integers at bytes 16 and 20.
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(static_cast<unsigned char>(png[19]), 7);
  EXPECT_EQ(static_cast<unsigned char>(png[23]), 5);
}

TEST(Image, TextIsDrawnWhereItsWidthSays) {
  Image img(80, 20);
  const int w = img.draw_text(2, 3, "-1.5e3", {0, 0, 0}, 2);
  EXPECT_EQ(w, 6 * 6 * 2);
  EXPECT_EQ(text_width("-1.5e3", 2), w - 2);  // no gap after the last glyph
  int ink = 0, outside = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 80; ++x) {
      const bool dark = img.at(x, y) == Rgb{0, 0, 0};
      ink += dark;
      outside += dark && (x < 2 || x >= 2 + w || y < 3 || y >= 3 + text_height(2));
    }
  EXPECT_GT(ink, 50);
  EXPECT_EQ(outside, 0);
  EXPECT_THROW(Image(0, 5), InputError);
}

}  // namespace
}  // namespace evenmesh::plot
