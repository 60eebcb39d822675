#pragma once
// A small ray-casting renderer for the mesh figures (paper Figs. 4-7): an orthographic camera, one primary ray
// per sample through engine/geometry/bvh.h (TriangleBvh::intersect, Embree underneath), headlight + ambient
// shading, and a wireframe drawn in screen space. Design: docs/figures.md, "How the figures are drawn".

#include "engine/core/types.h"
#include "engine/mesh/soup.h"
#include "tools/plot/colormap.h"
#include "tools/plot/image.h"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace evenmesh::plot {

/// What is rendered: triangles (any soup: no manifoldness or orientation needed), with optional per-triangle
/// drawn-edge masks and per-vertex scalar values.
struct RenderMesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  /// Empty: every edge is drawn. Else one entry per triangle; bit i set = draw the edge from corner i to
  /// corner (i + 1) % 3.
  std::vector<std::uint8_t> edge_mask;
  /// Empty: no feature lines. Else one entry per triangle, as edge_mask: the edges drawn as feature lines
  /// (RenderOptions::feature_wire, feature_width), over the wireframe, with or without it.
  std::vector<std::uint8_t> feature_mask;
  /// Empty: uniform colours (RenderOptions::front / back). Else one value per vertex, interpolated over each
  /// triangle and coloured through RenderOptions::colormap over [value_low, value_high].
  std::vector<double> values;
};

/// An orthographic camera. A pixel (px, py) (pixel centres at half-integers, py growing downwards) looks from
/// center + (px - width/2)·pixel_size·right - (py - height/2)·pixel_size·up + depth·toward_eye along -toward_eye.
struct Camera {
  Vec3 center{0, 0, 0};
  Vec3 right{1, 0, 0}, up{0, 1, 0}, toward_eye{0, 0, 1};  ///< orthonormal, right-handed (right x up = toward_eye)
  double pixel_size = 1;                                  ///< world units per pixel
  double depth = 1;  ///< distance from center to the ray origins (beyond every point of the scene)
  int width = 1, height = 1;
};

/// A view of a scene given as its points: looking at it from azimuth / elevation (degrees) around the `up`
/// axis. Azimuth 0 looks along -front; positive azimuths turn the eye towards up x front, positive elevations
/// raise it. up and front are unit axis vectors, orthogonal (for example +y and +z, the Stanford models).
struct ViewOptions {
  double azimuth_deg = 30;
  double elevation_deg = 20;
  Vec3 up{0, 1, 0};
  Vec3 front{0, 0, 1};
  double zoom = 1;            ///< > 1 magnifies about the focus point
  std::optional<Vec3> focus;  ///< the point in the image centre (default: the middle of the fitted view)
  double margin = 0.04;       ///< empty border around the fitted view, as a fraction of its size
};

/// A camera for a width x height image that shows every point (zoom 1), the view's axes as given. Throws
/// InputError when the view axes are not orthogonal unit axes, a size is < 1, zoom is not > 0, or there are
/// no points.
Camera fit_camera(std::span<const Vec3> points, const ViewOptions& view, int width, int height);

enum class Shading {
  kFlat,    ///< one normal per triangle: the facets show
  kSmooth,  ///< angle-weighted vertex normals interpolated over each triangle
};

struct RenderOptions {
  int samples = 3;  ///< samples per pixel along each axis (samples^2 per pixel), 1..8
  int threads = 0;  ///< worker threads (0: all)
  Shading shading = Shading::kFlat;
  bool wireframe = true;
  double wire_width = 1.0;  ///< px
  double wire_opacity = 0.85;
  /// Dense meshes: the wires of a triangle whose screen size (the side of an equilateral triangle of the
  /// same projected area) is below wire_fade_below wire widths fade in proportion, to at most 35 % of
  /// their opacity, so that a dense wireframe shows as texture instead of covering the surface. 0: never.
  double wire_fade_below = 5.0;
  Rgb wire{25, 25, 30};
  Rgb feature_wire{215, 35, 35};  ///< feature lines (RenderMesh::feature_mask)
  double feature_width = 3.0;     ///< px
  Rgb front{200, 205, 215};       ///< the side the triangle's corner order makes counter-clockwise
  Rgb back{225, 170, 120};        ///< the other side (seen through holes, or where the orientation flips)
  Rgb background{255, 255, 255};
  double ambient = 0.22;   ///< fraction of the colour lit regardless of orientation
  double specular = 0.18;  ///< strength of the highlight
  Colormap colormap = Colormap::kViridis;
  double value_low = 0, value_high = 1;  ///< the values mapped to the ends of the colour map
};

/// Renders `mesh` through `camera`: options.samples x options.samples stratified sub-pixel samples per pixel
/// (a fixed grid, no randomness), averaged. Only the edges in RenderMesh::edge_mask are drawn, an edge shared
/// by two visible faces half on each side, with the same width in pixels however the face is inclined; the
/// feature lines go over the wireframe, wider and in their own colour. Tiles run in parallel on
/// options.threads threads in a scoped arena, and the image is the same for any thread count. Re-entrant,
/// no global state. Throws InputError for an index out of range, a mask or value array of the wrong
/// length, or samples outside 1..8; Error if Embree fails.
Image render(const RenderMesh& mesh, const Camera& camera, const RenderOptions& options);

/// Angle-weighted unit vertex normals of a triangle soup (zero where undefined); exposed for tests.
std::vector<Vec3> soup_vertex_normals(std::span<const Vec3> positions, std::span<const Triangle> triangles);

}  // namespace evenmesh::plot
