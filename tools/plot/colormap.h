#pragma once
// Colour maps for scalar fields on rendered meshes and the colour bar that explains them.
//
// Thread safety: re-entrant, no global state.

#include "tools/plot/image.h"

#include <string>

namespace evenmesh::plot {

enum class Colormap {
  kViridis,   ///< perceptually uniform, dark blue (low) to yellow (high); readable in grey scale
  kCoolWarm,  ///< diverging blue (low) - light grey - red (high)
};

/// The colour of t in [0, 1] (clamped; NaN gives mid grey) under `map`, as linear-interpolated control points.
struct LinearRgb {
  double r = 0, g = 0, b = 0;
};
[[nodiscard]] LinearRgb colormap(Colormap map, double t);

/// Draws a vertical colour bar into `image`: a w x h gradient with its top-left corner at (x, y), high values
/// at the top, a black frame, tick labels (low, high and up to three values between, in the 5x7 font at
/// `scale`) to the right of the bar and `title` above it. Returns the width used, labels included.
int draw_colorbar(Image& image, int x, int y, int w, int h, Colormap map, double low, double high,
                  const std::string& title, int scale = 2);

/// Width draw_colorbar will use for these values (so callers can reserve the space before drawing).
[[nodiscard]] int colorbar_width(int w, double low, double high, const std::string& title, int scale = 2);

/// A short label for a value ("%.4g"-like, without a trailing exponent when not needed).
[[nodiscard]] std::string short_number(double v);

}  // namespace evenmesh::plot
