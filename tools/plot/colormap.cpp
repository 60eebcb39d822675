#include "tools/plot/colormap.h"

#include "tools/plot/svg_chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

namespace evenmesh::plot {
namespace {

using Stop = std::array<double, 3>;

// matplotlib's viridis sampled at 9 points; linear interpolation between them stays within a few 1/255 of it.
constexpr Stop kViridis[] = {{68, 1, 84},    {71, 45, 123}, {59, 82, 139},  {44, 114, 142}, {33, 145, 140},
                             {40, 174, 128}, {94, 201, 98}, {173, 220, 48}, {253, 231, 37}};
// Moreland's diverging cool-warm map, 5 points.
constexpr Stop kCoolWarm[] = {{59, 76, 192}, {141, 176, 254}, {221, 221, 221}, {244, 154, 123}, {180, 4, 38}};

LinearRgb interpolate(std::span<const Stop> stops, double t) {
  const double x = t * double(stops.size() - 1);
  const std::size_t i = std::min(stops.size() - 2, std::size_t(std::floor(x)));
  const double f = x - double(i);
  const Stop& a = stops[i];
  const Stop& b = stops[i + 1];
  return {(a[0] + f * (b[0] - a[0])) / 255, (a[1] + f * (b[1] - a[1])) / 255, (a[2] + f * (b[2] - a[2])) / 255};
}

Rgb to_rgb(const LinearRgb& c) {
  auto q = [](double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  return {q(c.r), q(c.g), q(c.b)};
}

constexpr Rgb kInk{20, 20, 20};

/// The labelled values of a bar: both ends, and the nice ticks in between that keep clear of them.
std::vector<double> bar_ticks(double low, double high, int h, int scale) {
  std::vector<double> t{low};
  if (high > low) {
    const double clearance = 1.6 * text_height(scale) / std::max(1, h) * (high - low);
    for (const double v : linear_ticks(low, high, 4))
      if (v - low > clearance && high - v > clearance) t.push_back(v);
    t.push_back(high);
  }
  return t;
}

}  // namespace

LinearRgb colormap(Colormap map, double t) {
  if (std::isnan(t)) return {0.5, 0.5, 0.5};
  t = std::clamp(t, 0.0, 1.0);
  switch (map) {
    case Colormap::kViridis:
      return interpolate(kViridis, t);
    case Colormap::kCoolWarm:
      return interpolate(kCoolWarm, t);
  }
  return {0.5, 0.5, 0.5};
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

int colorbar_width(int w, double low, double high, const std::string& title, int scale) {
  int labels = 0;
  for (const double v : bar_ticks(low, high, 256, scale)) labels = std::max(labels, text_width(short_number(v), scale));
  return std::max(w + 6 * scale + labels, text_width(title, scale));
}

int draw_colorbar(Image& image, int x, int y, int w, int h, Colormap map, double low, double high,
                  const std::string& title, int scale) {
  // The title clears the top tick label, which is centred on the bar's top edge.
  if (!title.empty()) image.draw_text(x, y - 2 * text_height(scale) - 2 * scale, title, kInk, scale);
  for (int j = 0; j < h; ++j) {
    const double t = h > 1 ? 1.0 - double(j) / double(h - 1) : 0.5;
    image.fill_rect(x, y + j, x + w, y + j + 1, to_rgb(colormap(map, t)));
  }
  image.fill_rect(x - 1, y - 1, x + w + 1, y, kInk);
  image.fill_rect(x - 1, y + h, x + w + 1, y + h + 1, kInk);
  image.fill_rect(x - 1, y, x, y + h, kInk);
  image.fill_rect(x + w, y, x + w + 1, y + h, kInk);
  int used = w;
  for (const double v : bar_ticks(low, high, h, scale)) {
    const double t = high > low ? (v - low) / (high - low) : 0.5;
    const int ty = y + int(std::lround((1 - t) * (h - 1)));
    image.fill_rect(x + w, ty, x + w + 3 * scale, ty + 1, kInk);
    used = std::max(
        used,
        w + 5 * scale + image.draw_text(x + w + 5 * scale, ty - text_height(scale) / 2, short_number(v), kInk, scale));
  }
  return std::max(used, text_width(title, scale));
}

}  // namespace evenmesh::plot
