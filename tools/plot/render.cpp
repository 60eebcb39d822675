#include "tools/plot/render.h"

#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/geometry/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace evenmesh::plot {
namespace {

constexpr int kTile = 16;  // pixels per tile side: the unit of parallel work

bool is_axis(const Vec3& v) {
  int ones = 0, zeros = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) == 1)
      ++ones;
    else if (v[i] == 0)
      ++zeros;
  }
  return ones == 1 && zeros == 2;
}

/// Colour in [0, 1] per channel.
struct Colour {
  double r = 0, g = 0, b = 0;
};
Colour from_rgb(Rgb c) { return {c.r / 255.0, c.g / 255.0, c.b / 255.0}; }
Colour mix(const Colour& a, const Colour& b, double t) {
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

/// Everything a sample needs, computed once per render.
struct Scene {
  const RenderMesh& mesh;
  const Camera& cam;
  const RenderOptions& opt;
  TriangleBvh bvh;
  std::vector<Vec3> face_normals;    // unit (zero if degenerate), following the corner order
  std::vector<Vec3> vertex_normals;  // only for smooth shading
  Vec3 light;                        // unit, towards the light
  Vec3 half;                         // Blinn half vector of light and eye
  Colour front, back, wire, feature_wire, background;
};

/// Screen position (pixels, fractional) of a world point.
std::array<double, 2> to_screen(const Camera& c, const Vec3& p) {
  const Vec3 d = p - c.center;
  return {d.dot(c.right) / c.pixel_size + 0.5 * c.width, 0.5 * c.height - d.dot(c.up) / c.pixel_size};
}

struct WireHit {
  double distance;  // pixels to the nearest drawn edge line (infinity when none is drawn)
  double size;      // pixels: the side of an equilateral triangle with the projected triangle's area
};

/// Where (x, y) lies relative to the projected edges of triangle t that `mask` draws.
WireHit wire_distance(const Scene& s, std::size_t t, std::uint8_t mask, double x, double y) {
  const Triangle& tri = s.mesh.triangles[t];
  std::array<std::array<double, 2>, 3> q;
  for (int i = 0; i < 3; ++i) q[std::size_t(i)] = to_screen(s.cam, s.mesh.positions[tri[std::size_t(i)]]);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (!(mask & (1u << i))) continue;
    const auto& a = q[std::size_t(i)];
    const auto& b = q[std::size_t((i + 1) % 3)];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double len = std::hypot(ex, ey);
    if (len < 1e-9) continue;  // the edge is seen end-on: it covers no pixels
    best = std::min(best, std::abs(ex * (y - a[1]) - ey * (x - a[0])) / len);
  }
  const double area =
      0.5 * std::abs((q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]));
  return {best, std::sqrt(4 * area / std::sqrt(3.0))};
}

Colour shade_sample(const Scene& s, double x, double y) {
  const Camera& c = s.cam;
  const Vec3 origin = c.center + ((x - 0.5 * c.width) * c.pixel_size) * c.right -
                      ((y - 0.5 * c.height) * c.pixel_size) * c.up + c.depth * c.toward_eye;
  const std::optional<RayHit> hit =
      s.bvh.intersect(origin, -c.toward_eye, 0.0, std::numeric_limits<double>::infinity());
  if (!hit) return s.background;
  const std::size_t t = hit->face.idx();
  const Triangle& tri = s.mesh.triangles[t];
  const Vec3& bc = hit->barycentric;

  const Vec3 fn = s.face_normals[t];
  const bool front_side = fn.dot(c.toward_eye) >= 0;
  Vec3 n = fn;
  if (s.opt.shading == Shading::kSmooth) {
    const Vec3 sn =
        bc[0] * s.vertex_normals[tri[0]] + bc[1] * s.vertex_normals[tri[1]] + bc[2] * s.vertex_normals[tri[2]];
    // Where the soup's orientation is inconsistent the vertex normals can oppose the face: keep the face's.
    if (sn.squaredNorm() > 1e-24 && sn.dot(fn) > 0) n = sn.normalized();
  }
  if (!front_side) n = -n;  // two-sided lighting

  Colour base = front_side ? s.front : s.back;
  if (!s.mesh.values.empty()) {
    const double v = bc[0] * s.mesh.values[tri[0]] + bc[1] * s.mesh.values[tri[1]] + bc[2] * s.mesh.values[tri[2]];
    const double span = s.opt.value_high - s.opt.value_low;
    const LinearRgb m = colormap(s.opt.colormap, span > 0 ? (v - s.opt.value_low) / span : 0.5);
    base = {m.r, m.g, m.b};
    if (!front_side) base = mix(base, Colour{0.5, 0.5, 0.5}, 0.5);
  }
  const double diffuse = std::max(0.0, n.dot(s.light));
  const double spec = s.opt.specular * std::pow(std::max(0.0, n.dot(s.half)), 40.0);
  const double k = s.opt.ambient + (1 - s.opt.ambient) * diffuse;
  Colour out{base.r * k + spec, base.g * k + spec, base.b * k + spec};

  if (s.opt.wireframe) {
    const WireHit w = wire_distance(s, t, s.mesh.edge_mask.empty() ? 0x7 : s.mesh.edge_mask[t], x, y);
    // Full wire colour within half the width, fading out over half a pixel beyond it (smooth edges even
    // with one sample per pixel).
    double alpha = std::clamp(0.5 * s.opt.wire_width + 0.5 - w.distance, 0.0, 1.0) * s.opt.wire_opacity;
    if (s.opt.wire_fade_below > 0) alpha *= std::clamp(w.size / (s.opt.wire_fade_below * s.opt.wire_width), 0.35, 1.0);
    out = mix(out, s.wire, alpha);
  }
  if (!s.mesh.feature_mask.empty() && s.mesh.feature_mask[t] != 0) {
    const WireHit w = wire_distance(s, t, s.mesh.feature_mask[t], x, y);
    out = mix(out, s.feature_wire, std::clamp(0.5 * s.opt.feature_width + 0.5 - w.distance, 0.0, 1.0));
  }
  return out;
}

}  // namespace

std::vector<Vec3> soup_vertex_normals(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
  std::vector<Vec3> n(positions.size(), Vec3::Zero());
  for (const Triangle& t : triangles) {
    const Vec3 fn = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    const double len = fn.norm();
    if (!(len > 0)) continue;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = positions[t[std::size_t(i)]];
      const Vec3 a = positions[t[std::size_t((i + 1) % 3)]] - p, b = positions[t[std::size_t((i + 2) % 3)]] - p;
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
      n[t[std::size_t(i)]] += angle * (fn / len);
    }
  }
  for (Vec3& v : n) {
    const double len = v.norm();
    v = len > 0 ? Vec3(v / len) : Vec3(Vec3::Zero());
  }
  return n;
}

Camera fit_camera(std::span<const Vec3> points, const ViewOptions& view, int width, int height) {
  if (width < 1 || height < 1) throw InputError("image size must be at least 1 x 1");
  if (!is_axis(view.up) || !is_axis(view.front) || view.up.dot(view.front) != 0)
    throw InputError("the view's up and front must be two different coordinate axes");
  if (!(view.zoom > 0) || !std::isfinite(view.zoom)) throw InputError("zoom must be a positive number");
  if (points.empty()) throw InputError("nothing to render: no points");
  constexpr double kDeg = std::numbers::pi / 180;
  const double az = view.azimuth_deg * kDeg, el = view.elevation_deg * kDeg;
  const Vec3 side = view.up.cross(view.front);
  Camera c;
  c.width = width;
  c.height = height;
  c.toward_eye =
      (std::cos(el) * (std::cos(az) * view.front + std::sin(az) * side) + std::sin(el) * view.up).normalized();
  // Looking straight down the up axis leaves the roll open: use the front axis as the screen's up then.
  const Vec3 up_hint =
      std::abs(c.toward_eye.dot(view.up)) > 0.999 ? Vec3(-std::copysign(1.0, el) * view.front) : view.up;
  c.right = up_hint.cross(c.toward_eye).normalized();
  c.up = c.toward_eye.cross(c.right);

  double lo_r = std::numeric_limits<double>::infinity(), hi_r = -lo_r, lo_u = lo_r, hi_u = -lo_r;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw InputError("a vertex has a non-finite coordinate");
    lo_r = std::min(lo_r, p.dot(c.right));
    hi_r = std::max(hi_r, p.dot(c.right));
    lo_u = std::min(lo_u, p.dot(c.up));
    hi_u = std::max(hi_u, p.dot(c.up));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 box_center = 0.5 * (lo + hi);
  const double diagonal = (hi - lo).norm();
  const double extent_r = std::max(hi_r - lo_r, 1e-12 * (1 + diagonal));
  const double extent_u = std::max(hi_u - lo_u, 1e-12 * (1 + diagonal));
  c.pixel_size = std::max(extent_r / width, extent_u / height) * (1 + 2 * view.margin) / view.zoom;
  // The view's middle: the centre of the projected extents, placed on the box centre's depth.
  const double along = box_center.dot(c.toward_eye);
  c.center = view.focus ? *view.focus
                        : Vec3(0.5 * (lo_r + hi_r) * c.right + 0.5 * (lo_u + hi_u) * c.up + along * c.toward_eye);
  double front_most = 0;
  for (const Vec3& p : points) front_most = std::max(front_most, (p - c.center).dot(c.toward_eye));
  c.depth = front_most + 0.05 * diagonal + 1e-9;
  return c;
}

Image render(const RenderMesh& mesh, const Camera& camera, const RenderOptions& options) {
  if (options.samples < 1 || options.samples > 8) throw InputError("samples per axis must be in 1..8");
  if (!mesh.edge_mask.empty() && mesh.edge_mask.size() != mesh.triangles.size())
    throw InputError("render: the edge mask needs one entry per triangle");
  if (!mesh.feature_mask.empty() && mesh.feature_mask.size() != mesh.triangles.size())
    throw InputError("render: the feature mask needs one entry per triangle");
  if (!mesh.values.empty() && mesh.values.size() != mesh.positions.size())
    throw InputError("render: the values need one entry per vertex");
  return run_with_threads(options.threads, [&] {
    Scene s{mesh, camera, options, TriangleBvh(mesh.positions, mesh.triangles), {}, {}, {}, {}, {}, {}, {}, {}, {}};
    s.face_normals.resize(mesh.triangles.size());
    parallel_for(std::size_t(0), mesh.triangles.size(), [&](std::size_t t) {
      const Triangle& tri = mesh.triangles[t];
      const Vec3 n =
          (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]);
      const double len = n.norm();
      s.face_normals[t] = len > 0 ? Vec3(n / len) : Vec3(Vec3::Zero());
    });
    if (options.shading == Shading::kSmooth) s.vertex_normals = soup_vertex_normals(mesh.positions, mesh.triangles);
    // A headlight raised a little above and left of the eye, so silhouettes do not all look alike.
    s.light = (camera.toward_eye + 0.35 * camera.up - 0.25 * camera.right).normalized();
    s.half = (s.light + camera.toward_eye).normalized();
    s.front = from_rgb(options.front);
    s.back = from_rgb(options.back);
    s.wire = from_rgb(options.wire);
    s.feature_wire = from_rgb(options.feature_wire);
    s.background = from_rgb(options.background);

    Image image(camera.width, camera.height, options.background);
    const int tiles_x = (camera.width + kTile - 1) / kTile, tiles_y = (camera.height + kTile - 1) / kTile;
    const int n = options.samples;
    const double inv = 1.0 / double(n * n);
    parallel_for(
        0, tiles_x * tiles_y,
        [&](int tile) {
          const int x0 = (tile % tiles_x) * kTile, y0 = (tile / tiles_x) * kTile;
          for (int y = y0; y < std::min(y0 + kTile, camera.height); ++y)
            for (int x = x0; x < std::min(x0 + kTile, camera.width); ++x) {
              Colour sum;
              for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                  const Colour c = shade_sample(s, x + (i + 0.5) / n, y + (j + 0.5) / n);
                  sum.r += c.r;
                  sum.g += c.g;
                  sum.b += c.b;
                }
              auto q = [&](double v) { return std::uint8_t(std::lround(std::clamp(v * inv, 0.0, 1.0) * 255)); };
              image.set(x, y, {q(sum.r), q(sum.g), q(sum.b)});  // each pixel is written by one tile only
            }
        },
        1);
    return image;
  });
}

}  // namespace evenmesh::plot
