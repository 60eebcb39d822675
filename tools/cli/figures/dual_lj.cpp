// `figures dual-lj`: Fig. 7, the dual coloured by the Lennard-Jones potential (docs/figures.md).
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

DualFigure dual_figure(const std::string& path, const DualLjArgs& a) {
  const Mesh mesh = build_or_suggest_repair(read_mesh(path).soup, path).mesh;
  DualOptions options;
  options.placement = a.circumcenter ? DualPlacement::kCircumcenter : DualPlacement::kCentroid;
  const DualMesh dual = make_dual(mesh, options);
  if (dual.soup.num_faces() == 0) throw InputError(path + ": the dual mesh has no faces (no interior vertices)");
  DualFigure fig;
  // Default, as `evenmesh dual` ([A21], docs/dual.md "Length scale"): each mesh is scaled so that its mean
  // edge is the paper's 2.25, so both commands print the same potentials. "lj-minimum" instead puts each
  // dual's mean bond at the potential's minimum 2^(1/6) sigma (a perfectly uniform carbon mesh at rest).
  if (a.bond == "mean-edge") {
    fig.factor = paper_unit_scale(mean_edge_length(mesh));
  } else if (a.bond == "lj-minimum") {
    fig.factor = std::pow(2.0, 1.0 / 6.0) * a.lj.sigma / dual.stats.bond_mean;
  } else if (a.bond == "none") {
    fig.factor = 1;
  } else {
    const double target = parse_numbers(a.bond, 1, "--bond", "mean-edge, lj-minimum, none or a mean bond length")[0];
    if (!(target > 0)) throw InputError("--bond: the mean bond length must be > 0");
    fig.factor = target / dual.stats.bond_mean;
  }
  if (!std::isfinite(fig.factor) || !(fig.factor > 0)) throw InputError(path + ": the dual's bonds have no length");
  std::vector<Vec3> atoms(dual.soup.positions.size());
  for (std::size_t i = 0; i < atoms.size(); ++i) atoms[i] = fig.factor * dual.soup.positions[i];
  fig.lj = lennard_jones(atoms, a.lj);

  fig.finite_min = INFINITY;
  fig.finite_max = -INFINITY;
  for (const double u : fig.lj.potential)
    if (std::isfinite(u)) fig.finite_min = std::min(fig.finite_min, u), fig.finite_max = std::max(fig.finite_max, u);

  // Rendering: the dual's own coordinates (so a primal and its dual share a camera), one centroid per polygon
  // whose value is the mean of its corners' (so the colour varies smoothly across the polygon), fans
  // centroid -> side, and only the sides (corner 1 -> 2 of each fan triangle) drawn as wireframe.
  plot::RenderMesh& r = fig.render;
  r.positions = dual.soup.positions;
  r.values.assign(fig.lj.potential.begin(), fig.lj.potential.end());
  for (double& v : r.values)
    if (!std::isfinite(v)) v = fig.finite_max;
  for (std::size_t f = 0; f < dual.soup.num_faces(); ++f) {
    const std::uint32_t b = dual.soup.offsets[f], e = dual.soup.offsets[f + 1];
    Vec3 c = Vec3::Zero();
    double value = 0;
    for (std::uint32_t k = b; k < e; ++k)
      c += r.positions[dual.soup.indices[k]], value += r.values[dual.soup.indices[k]];
    const auto centre = std::uint32_t(r.positions.size());
    r.positions.push_back(c / double(e - b));
    r.values.push_back(value / double(e - b));
    for (std::uint32_t k = b; k < e; ++k) {
      const std::uint32_t next = k + 1 == e ? b : k + 1;
      r.triangles.push_back({centre, dual.soup.indices[k], dual.soup.indices[next]});
      r.edge_mask.push_back(0x2);
    }
    ++fig.polygons;
    fig.hexagons += e - b == 6;
  }
  return fig;
}

/// The q-quantile of sorted values (the nearest rank below).
double percentile(const std::vector<double>& sorted, double q) {
  return sorted[std::size_t(std::floor(q * double(sorted.size() - 1)))];
}

constexpr double kClipLow = 0.01, kClipHigh = 0.99;

int run_dual_lj(const DualLjArgs& a) {
  check_output(a.output, ".png");
  (void)view_options(a.view);
  (void)parse_size(a.view.size);
  check_options(a.lj);
  std::optional<std::pair<double, double>> range;
  if (!a.range.empty()) {
    const std::vector<double> r = parse_numbers(a.range, 2, "--range", "LOW,HIGH");
    if (!(r[0] < r[1])) throw InputError("--range: LOW must be less than HIGH");
    range = {r[0], r[1]};
  }
  if (a.bond != "mean-edge" && a.bond != "lj-minimum" && a.bond != "none")
    (void)parse_numbers(a.bond, 1, "--bond", "mean-edge, lj-minimum, none or a number");

  std::vector<DualFigure> figs;
  run_with_threads(a.view.threads, [&] {
    for (const std::string& path : a.meshes) figs.push_back(dual_figure(path, a));
  });
  double lo = INFINITY, hi = -INFINITY;
  std::vector<double> last;  // the last mesh's finite potentials, sorted: the default colour range
  for (std::size_t i = 0; i < figs.size(); ++i) {
    const DualFigure& f = figs[i];
    std::printf(
        "%s: dual %zu atoms, %zu polygons (%.1f %% hexagons), scale %.6g; Lennard-Jones U from %.6g to %.6g "
        "(mean %.6g)\n",
        a.meshes[i].c_str(), f.lj.potential.size(), f.polygons,
        f.polygons ? 100.0 * double(f.hexagons) / double(f.polygons) : 0.0, f.factor, f.lj.min, f.lj.max, f.lj.mean);
    lo = std::min(lo, f.finite_min);
    hi = std::max(hi, f.finite_max);
    std::vector<double> mine;
    for (const double u : f.lj.potential)
      if (std::isfinite(u)) mine.push_back(u);
    if (!mine.empty()) {
      std::sort(mine.begin(), mine.end());
      std::printf(
          "  percentiles of U: 1 %% %.4g, 5 %% %.4g, 25 %% %.4g, 50 %% %.4g, 75 %% %.4g, 95 %% %.4g, 99 %% %.4g\n",
          percentile(mine, 0.01), percentile(mine, 0.05), percentile(mine, 0.25), percentile(mine, 0.5),
          percentile(mine, 0.75), percentile(mine, 0.95), percentile(mine, 0.99));
    }
    last = std::move(mine);
  }
  // An irregular mesh has atoms almost on top of each other, whose (sigma/r)^12 term reaches 1e8 and more
  // (docs/figures.md, "Fig. 7", gives the bundled rocker-arm's spread); a colour map over the full range would
  // show nothing else.
  // By default the map spans the 1st to 99th percentile of the last mesh (the processed one, in a
  // before / after figure), atoms outside it get the end colours, and the bar says that it is clipped.
  bool clipped = false;
  if (range) {
    lo = range->first;
    hi = range->second;
  } else if (last.size() >= 2) {
    const double p_lo = percentile(last, kClipLow), p_hi = percentile(last, kClipHigh);
    if (p_lo < p_hi) {
      clipped = p_lo > lo || p_hi < hi;
      lo = p_lo;
      hi = p_hi;
    }
  }
  if (!(lo < hi)) hi = lo + 1;
  std::printf("colour range %.6g to %.6g%s\n", lo, hi, clipped ? " (1st to 99th percentile of the last mesh)" : "");

  plot::RenderOptions options = render_options(a.view, plot::Shading::kSmooth);
  options.value_low = lo;
  options.value_high = hi;
  options.colormap = plot::Colormap::kViridis;
  options.wire = {15, 15, 15};
  options.wire_opacity = 0.6;
  std::vector<const plot::RenderMesh*> ptrs;
  for (const DualFigure& f : figs) ptrs.push_back(&f.render);
  const std::vector<Image> panels = render_panels(ptrs, a.view, options);

  std::vector<std::string> captions;
  for (std::size_t i = 0; i < figs.size(); ++i) {
    const std::string name = i < a.captions.size() ? a.captions[i] : stem(a.meshes[i]);
    captions.push_back(name + ": U " + plot::short_number(figs[i].lj.min) + " to " +
                       plot::short_number(figs[i].lj.max));
  }
  constexpr int kScale = 2, kBarW = 28;
  const std::string bar_title = "LJ U";
  const int bar_space = plot::colorbar_width(kBarW, lo, hi, bar_title, kScale) + 40;
  Image out = side_by_side(panels, captions, bar_space);
  const int bar_h = std::max(60, panels[0].height() * 3 / 5);
  const int bar_x = out.width() - bar_space + 16;
  const int bar_y = (panels[0].height() - bar_h) / 2;
  plot::draw_colorbar(out, bar_x, bar_y, kBarW, bar_h, options.colormap, lo, hi, bar_title, kScale);
  if (clipped) out.draw_text(bar_x, bar_y + bar_h + 4 * kScale, "1-99 %", Rgb{90, 90, 90}, kScale);
  plot::write_png(a.output, out);
  wrote(a.output);
  return kExitOk;
}

}  // namespace evenmesh::cli::figures
