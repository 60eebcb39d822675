// `figures render`: Figs. 4-6, shaded renders side by side (docs/figures.md).
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

plot::RenderMesh render_mesh_of(const TriangleSoup& soup) {
  plot::RenderMesh m;
  m.positions = soup.positions;
  m.triangles = soup.triangles;
  return m;
}

/// The file's mesh, with its feature edges (OBJ `l` lines, a PLY `edge` element: what `remesh
/// --write-features` writes) as feature lines unless `features` is false.
plot::RenderMesh render_mesh_of(const ReadResult& read, bool features) {
  plot::RenderMesh m = render_mesh_of(read.soup);
  if (!features || read.feature_edges.empty()) return m;
  std::vector<std::uint64_t> keys;
  keys.reserve(read.feature_edges.size());
  const auto key = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (const auto& [a, b] : read.feature_edges) keys.push_back(key(a, b));
  std::sort(keys.begin(), keys.end());
  m.feature_mask.assign(m.triangles.size(), 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int i = 0; i < 3; ++i)
      if (std::binary_search(keys.begin(), keys.end(),
                             key(m.triangles[t][std::size_t(i)], m.triangles[t][std::size_t((i + 1) % 3)])))
        m.feature_mask[t] = std::uint8_t(m.feature_mask[t] | (1u << i));
  return m;
}

/// The points a view must show: the vertices the triangles use.
std::vector<Vec3> used_points(const std::vector<const plot::RenderMesh*>& meshes) {
  std::vector<Vec3> pts;
  for (const plot::RenderMesh* m : meshes) {
    std::vector<char> used(m->positions.size(), 0);
    for (const Triangle& t : m->triangles)
      for (const std::uint32_t v : t) used[v] = 1;
    for (std::size_t i = 0; i < used.size(); ++i)
      if (used[i]) pts.push_back(m->positions[i]);
  }
  return pts;
}

/// Renders the meshes with one camera (fitted to all of them, so they appear at the same scale).
std::vector<Image> render_panels(const std::vector<const plot::RenderMesh*>& meshes, const ViewArgs& va,
                                 const plot::RenderOptions& options) {
  const auto [w, h] = parse_size(va.size);
  const plot::Camera cam = plot::fit_camera(used_points(meshes), view_options(va), w, h);
  std::vector<Image> panels;
  for (const plot::RenderMesh* m : meshes) panels.push_back(plot::render(*m, cam, options));
  if (va.no_crop) return panels;
  // The camera fits the scene to the tighter of the two image sides; trim the other side's empty border (the
  // same rectangle for every panel, so they stay aligned and at one scale).
  constexpr int kPad = 12;
  std::array<int, 4> box{w, h, 0, 0};
  for (const Image& p : panels) {
    const std::array<int, 4> b = plot::content_bounds(p, options.background);
    if (b[2] == 0) continue;
    box = {std::min(box[0], b[0]), std::min(box[1], b[1]), std::max(box[2], b[2]), std::max(box[3], b[3])};
  }
  if (box[2] == 0) return panels;
  for (Image& p : panels) p = p.crop(box[0] - kPad, box[1] - kPad, box[2] + kPad, box[3] + kPad);
  return panels;
}

int run_render(const RenderArgs& a) {
  check_output(a.output, ".png");
  (void)view_options(a.view);
  (void)parse_size(a.view.size);
  const plot::RenderOptions options = render_options(a.view, plot::Shading::kFlat);
  std::vector<plot::RenderMesh> meshes;
  for (const std::string& path : a.meshes) {
    meshes.push_back(render_mesh_of(read_mesh(path), !a.no_features));
    if (meshes.back().triangles.empty()) throw InputError(path + ": no triangles to render");
  }
  std::vector<const plot::RenderMesh*> ptrs;
  for (const plot::RenderMesh& m : meshes) ptrs.push_back(&m);
  const std::vector<Image> panels = render_panels(ptrs, a.view, options);
  plot::write_png(a.output, panels.size() == 1 && a.captions.empty() ? panels[0] : side_by_side(panels, a.captions));
  wrote(a.output);
  return kExitOk;
}

}  // namespace evenmesh::cli::figures
