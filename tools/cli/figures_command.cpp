// `evenmesh figures MODE ...`: the paper's figures as files a person can open (docs/figures.md).
//   progression LOG.csv -o DIR   Figs. 1/2: mean ± std of the edge length and the short / long counts per iteration
//   histogram MESH -o FILE.svg   Fig. 3: the edge-length histogram with emin and emax marked
//   render MESH [MESH...] -o FILE.png   Figs. 4-6: shaded renders with wireframe, several meshes side by side,
//                                       with the files' feature edges as red lines
//   dual-lj MESH [MESH...] -o FILE.png  Fig. 7: the dual mesh coloured by the per-atom Lennard-Jones potential
//   all --input IN --remeshed OUT --log LOG --report REP -o DIR   every one of them
// The charts are SVG (tools/plot/svg_chart.h), the renders PNG (tools/plot/render.h).
#include "engine/apps/dual.h"
#include "engine/apps/lennard_jones.h"
#include "engine/core/error.h"
#include "engine/core/parallel.h"
#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/stats/edge_stats.h"
#include "tools/cli/commands.h"
#include "tools/cli/interval.h"
#include "tools/cli/repair_input.h"
#include "tools/plot/colormap.h"
#include "tools/plot/image.h"
#include "tools/plot/remesh_figures.h"
#include "tools/plot/render.h"
#include "tools/cli/validators.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace evenmesh::cli {
namespace {

namespace fs = std::filesystem;
using plot::Image;
using plot::Rgb;

// ------------------------------------------------------------------------------------------------ helpers

std::string read_text(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(std::string(what) + " " + path + ": cannot open");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_text(path, "report"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("report " + path + ": not valid JSON (" + e.what() + ")");
  }
}

double json_number(const nlohmann::json& j, std::initializer_list<const char*> keys, const std::string& path) {
  const nlohmann::json* p = &j;
  std::string name;
  for (const char* k : keys) {
    name += name.empty() ? k : std::string(".") + k;
    if (!p->is_object() || !p->contains(k)) throw InputError("report " + path + ": no key " + name);
    p = &(*p)[k];
  }
  if (!p->is_number()) throw InputError("report " + path + ": " + name + " is not a number");
  return p->get<double>();
}

/// The absolute interval a remesh report used.
std::pair<double, double> report_interval(const nlohmann::json& j, const std::string& path) {
  return {json_number(j, {"interval", "emin"}, path), json_number(j, {"interval", "emax"}, path)};
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// Refuses an output with the wrong extension or in a folder that does not exist, before any work.
void check_output(const std::string& path, const char* extension) {
  if (lower_extension(path) != extension)
    throw InputError("output " + path + ": the file name must end in " + std::string(extension));
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("output " + path + ": folder " + dir.string() + " does not exist");
}

/// Creates the output folder of the multi-file modes (its parent must exist).
void make_output_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  const fs::path parent = fs::path(dir).has_parent_path() ? fs::path(dir).parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec))
    throw IoError("output folder " + dir + ": folder " + parent.string() + " does not exist");
  if (!fs::create_directory(dir, ec) || ec) throw IoError("output folder " + dir + ": cannot create it");
}

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

void wrote(const std::string& path) { std::printf("wrote %s\n", path.c_str()); }

// ------------------------------------------------------------------------------------------------ views

/// Camera and look options shared by the render, dual-lj and all modes.
struct ViewArgs {
  std::string view = "30,20";
  std::string up = "y";
  std::string front;  // default: from up
  std::string size = "1000x800";
  std::string focus;
  double zoom = 1;
  int samples = 3;
  double wire_width = 1.0;
  bool no_wireframe = false;
  bool no_crop = false;
  std::string shading;  // default per mode
  int threads = 0;
};

Vec3 parse_axis(const std::string& s, const char* option) {
  std::string t = s;
  double sign = 1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : 1;
    t.erase(0, 1);
  }
  for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (t == "x") return {sign, 0, 0};
  if (t == "y") return {0, sign, 0};
  if (t == "z") return {0, 0, sign};
  throw InputError(std::string(option) + ": '" + s + "' is not an axis (x, y, z, -x, -y or -z)");
}

std::vector<double> parse_numbers(const std::string& s, std::size_t count, const char* option, const char* form) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x))
      throw InputError(std::string(option) + ": '" + s + "' is not of the form " + form);
    v.push_back(x);
  }
  if (v.size() != count) throw InputError(std::string(option) + ": '" + s + "' is not of the form " + form);
  return v;
}

std::pair<int, int> parse_size(const std::string& s) {
  const std::size_t x = s.find_first_of("xX");
  int w = 0, h = 0;
  std::size_t uw = 0, uh = 0;
  try {
    if (x != std::string::npos) {
      w = std::stoi(s.substr(0, x), &uw);
      h = std::stoi(s.substr(x + 1), &uh);
    }
  } catch (const std::exception&) {
    uw = 0;
  }
  if (x == std::string::npos || uw != x || uh != s.size() - x - 1 || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError("--size: '" + s + "' is not WIDTHxHEIGHT with both in 16..8192 (for example 1000x800)");
  return {w, h};
}

plot::ViewOptions view_options(const ViewArgs& a) {
  plot::ViewOptions v;
  const std::map<std::string, std::pair<double, double>> named = {{"front", {0, 0}},  {"back", {180, 0}},
                                                                  {"left", {-90, 0}}, {"right", {90, 0}},
                                                                  {"top", {0, 90}},   {"bottom", {0, -90}}};
  if (const auto it = named.find(a.view); it != named.end()) {
    v.azimuth_deg = it->second.first;
    v.elevation_deg = it->second.second;
  } else {
    const std::vector<double> ae = parse_numbers(a.view, 2, "--view",
                                                 "AZIMUTH,ELEVATION in degrees or a name "
                                                 "(front, back, left, right, top, bottom)");
    v.azimuth_deg = ae[0];
    v.elevation_deg = ae[1];
  }
  v.up = parse_axis(a.up, "--up");
  // The default front: +z for a y or x up axis (the Stanford models), -y for z up (the usual CAD view).
  v.front =
      a.front.empty() ? (std::abs(v.up.z()) == 1 ? Vec3(0, -1, 0) : Vec3(0, 0, 1)) : parse_axis(a.front, "--front");
  if (v.front.dot(v.up) != 0) throw InputError("--front must be another axis than --up");
  if (!(a.zoom > 0) || !std::isfinite(a.zoom)) throw InputError("--zoom must be a positive number");
  v.zoom = a.zoom;
  if (!a.focus.empty()) {
    const std::vector<double> f = parse_numbers(a.focus, 3, "--focus", "X,Y,Z");
    v.focus = Vec3(f[0], f[1], f[2]);
  }
  return v;
}

plot::RenderOptions render_options(const ViewArgs& a, plot::Shading default_shading) {
  plot::RenderOptions o;
  if (a.samples < 1 || a.samples > 8) throw InputError("--samples must be in 1..8");
  if (!(a.wire_width > 0) || !std::isfinite(a.wire_width)) throw InputError("--wire-width must be a positive number");
  o.samples = a.samples;
  o.threads = a.threads;
  o.wireframe = !a.no_wireframe;
  o.wire_width = a.wire_width;
  o.shading = default_shading;
  if (a.shading == "flat")
    o.shading = plot::Shading::kFlat;
  else if (a.shading == "smooth")
    o.shading = plot::Shading::kSmooth;
  else if (!a.shading.empty())
    throw InputError("--shading: '" + a.shading + "' is not flat or smooth");
  return o;
}

void add_view_options(CLI::App* cmd, ViewArgs& a) {
  cmd->add_option("--view", a.view,
                  "View direction: AZIMUTH,ELEVATION in degrees around the up axis, or front, "
                  "back, left, right, top, bottom")
      ->capture_default_str();
  cmd->add_option("--up", a.up, "The model's up axis: x, y, z, -x, -y or -z")->capture_default_str();
  cmd->add_option("--front", a.front,
                  "The axis the model faces (azimuth 0 looks at it); default +z, or -y when "
                  "--up is z");
  cmd->add_option("--size", a.size, "Image size WIDTHxHEIGHT in pixels (per panel)")->capture_default_str();
  cmd->add_option("--zoom", a.zoom, "Magnification about the focus (1: the whole model)")->capture_default_str();
  cmd->add_option("--focus", a.focus, "X,Y,Z: the model point in the image centre (for close-ups with --zoom)");
  cmd->add_option("--samples", a.samples, "Anti-aliasing: samples per pixel along each axis (1..8)")
      ->capture_default_str();
  cmd->add_option("--wire-width", a.wire_width, "Wireframe line width in pixels")->capture_default_str();
  cmd->add_flag("--no-wireframe", a.no_wireframe, "Shaded surface only");
  cmd->add_flag("--no-crop", a.no_crop,
                "Keep the full --size (default: trim the empty border, the same for all "
                "panels)");
  cmd->add_option("--shading", a.shading, "flat (facets show) or smooth (interpolated normals)");
  cmd->add_option("-t,--threads", a.threads, "Worker threads (0: all cores); the image does not depend on it")
      ->capture_default_str()
      ->check(at_least(0));
}

/// Places panels side by side on a white background, with a caption under each, and returns the image.
Image side_by_side(const std::vector<Image>& panels, const std::vector<std::string>& captions, int extra_right = 0) {
  constexpr int kScale = 2, kPad = 10;
  const bool any_caption =
      std::any_of(captions.begin(), captions.end(), [](const std::string& c) { return !c.empty(); });
  int w = 0, h = 0;
  for (const Image& p : panels) w += p.width(), h = std::max(h, p.height());
  const int caption_h = any_caption ? plot::text_height(kScale) + 2 * kPad : 0;
  Image out(w + extra_right, h + caption_h);
  int x = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    out.blit(panels[i], x, 0);
    if (i < captions.size() && !captions[i].empty()) {
      // A caption wider than its panel is drawn at half size, and shortened if it still does not fit, so that
      // captions of neighbouring panels never run into each other.
      std::string caption = captions[i];
      int scale = kScale;
      const int room = panels[i].width() - 2 * kPad;
      if (plot::text_width(caption, scale) > room) scale = 1;
      while (caption.size() > 3 && plot::text_width(caption, scale) > room)
        caption = caption.substr(0, caption.size() - 3) + "..";
      const int tw = plot::text_width(caption, scale);
      out.draw_text(x + std::max(kPad, (panels[i].width() - tw) / 2), h + kPad + (kScale - scale) * 3, caption,
                    Rgb{20, 20, 20}, scale);
    }
    x += panels[i].width();
  }
  return out;
}

// ------------------------------------------------------------------------------------------------ progression

struct ProgressionArgs {
  std::string log, output, report, title;
  double emin = std::nan(""), emax = std::nan("");
};

/// Reads the log (and the report, if any) into the charts' input.
plot::ProgressionInput progression_input(const ProgressionArgs& a) {
  plot::ProgressionInput in;
  in.what = a.log;
  const std::string text = read_text(a.log, "log");
  // The header first, so that a file that is not a log at all is named as such (not by its first bad row).
  const std::size_t first_row = text.find('\n');
  const plot::CsvTable header = plot::parse_csv(text.substr(0, first_row), a.log);
  for (const char* c : {"iteration", "mean", "std", "short", "long"})
    if (!header.find(c)) throw InputError(a.log + ": no column '" + c + "' (is it a log of evenmesh remesh --log?)");
  in.log = plot::parse_csv(text, a.log);
  if (in.log.rows.empty()) throw InputError(a.log + ": no iteration rows");
  in.title = a.title;
  if (!a.report.empty()) {
    const nlohmann::json j = read_json(a.report);
    const auto [lo, hi] = report_interval(j, a.report);
    in.emin = lo;
    in.emax = hi;
    plot::FinalPoint f;
    f.mean = json_number(j, {"output", "edge_length", "mean"}, a.report);
    f.std_dev = json_number(j, {"output", "edge_length", "std"}, a.report);
    f.short_edges = std::size_t(json_number(j, {"output", "short_edges"}, a.report));
    f.long_edges = std::size_t(json_number(j, {"output", "long_edges"}, a.report));
    in.final_point = f;
    if (in.title.empty() && j.contains("input") && j["input"].contains("path") && j["input"]["path"].is_string())
      in.title = stem(j["input"]["path"].get<std::string>());
  }
  if (!std::isnan(a.emin)) in.emin = a.emin;
  if (!std::isnan(a.emax)) in.emax = a.emax;
  if (in.emin && in.emax && !(*in.emin < *in.emax)) throw InputError("--emax must be greater than --emin");
  return in;
}

void write_progression(const plot::ProgressionInput& in, const std::string& dir) {
  const std::string length = (fs::path(dir) / "progression-length.svg").string();
  const std::string counts = (fs::path(dir) / "progression-counts.svg").string();
  const std::string both = (fs::path(dir) / "progression.svg").string();
  write_file_atomically(length, plot::progression_length_svg(in));
  wrote(length);
  write_file_atomically(counts, plot::progression_counts_svg(in));
  wrote(counts);
  write_file_atomically(both, plot::progression_svg(in));
  wrote(both);
}

int run_progression(const ProgressionArgs& a) {
  const plot::ProgressionInput in = progression_input(a);
  make_output_dir(a.output);
  if (!in.emin || !in.emax)
    std::printf("note: no interval given (--report, or --emin and --emax): the emin / emax lines are left out\n");
  write_progression(in, a.output);
  return kExitOk;
}

// ------------------------------------------------------------------------------------------------ histogram

struct HistogramArgs {
  std::string mesh, output, report, reference, title;
  double emin = std::nan(""), emax = std::nan("");
  RelativeTo relative_to = RelativeTo::kAbsolute;
  int bins = 60;
};

/// The interval of the histogram: from the report, or --emin / --emax resolved like `evenmesh remesh` does
/// (relative to the reference mesh, default the histogram's own mesh).
std::pair<double, double> histogram_interval(const HistogramArgs& a, const TriangleSoup& soup) {
  const bool given = !std::isnan(a.emin) || !std::isnan(a.emax);
  if (!a.report.empty() && given) throw InputError("give either --report or --emin/--emax, not both");
  if (!a.report.empty()) return report_interval(read_json(a.report), a.report);
  if (std::isnan(a.emin) || std::isnan(a.emax))
    throw InputError("the interval is needed: give --report FILE.json, or --emin and --emax");
  check_interval(IntervalArgs{a.emin, a.emax, a.relative_to});
  double scale = 1;
  if (a.relative_to != RelativeTo::kAbsolute)
    scale = relative_scale(a.reference.empty() ? soup : read_mesh(a.reference).soup, a.relative_to);
  return {a.emin * scale, a.emax * scale};
}

void write_histogram(const TriangleSoup& soup, double emin, double emax, int bins, const std::string& title,
                     const std::string& output) {
  plot::EdgeHistogramInput in;
  in.lengths = plot::soup_edge_lengths(soup);
  in.emin = emin;
  in.emax = emax;
  in.bins = bins;
  in.title = title;
  write_file_atomically(output, plot::edge_histogram_svg(in));
  wrote(output);
}

int run_histogram(const HistogramArgs& a) {
  check_output(a.output, ".svg");
  if (a.bins < 1 || a.bins > 10000) throw InputError("--bins must be in 1..10000");
  const TriangleSoup soup = read_mesh(a.mesh).soup;
  const auto [emin, emax] = histogram_interval(a, soup);
  write_histogram(soup, emin, emax, a.bins, a.title.empty() ? stem(a.mesh) : a.title, a.output);
  return kExitOk;
}

// ------------------------------------------------------------------------------------------------ render

struct RenderArgs {
  std::vector<std::string> meshes;
  std::string output;
  std::vector<std::string> captions;
  bool no_features = false;  // do not draw the files' feature edges
  ViewArgs view;
};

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

// ------------------------------------------------------------------------------------------------ dual-lj

struct DualLjArgs {
  std::vector<std::string> meshes;
  std::string output;
  std::vector<std::string> captions;
  std::string bond = "mean-edge";  // or "lj-minimum", "none" or a number
  std::string range;               // "LO,HI"; default: the union of the meshes' ranges
  LennardJonesOptions lj;
  bool circumcenter = false;
  ViewArgs view;
};

/// A dual mesh ready to render (fans from each polygon's centroid; only the polygon sides drawn) and its
/// per-atom potential.
struct DualFigure {
  plot::RenderMesh render;
  LennardJonesResult lj;
  double factor = 1;  // primal units -> LJ units
  double finite_min = 0, finite_max = 0;
  std::size_t polygons = 0, hexagons = 0;
};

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
  // An irregular mesh has atoms almost on top of each other, whose (sigma/r)^12 term reaches 1e8 and more (the
  // bundled rocker-arm's median atom is at +700); a colour map over the full range would show nothing else.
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

// ------------------------------------------------------------------------------------------------ all

struct AllArgs {
  std::string input, remeshed, log, report, output;
  bool dual = false;
  ViewArgs view;
};

int run_all(AllArgs& a) {
  (void)view_options(a.view);
  (void)parse_size(a.view.size);
  const plot::RenderOptions options = render_options(a.view, plot::Shading::kFlat);
  make_output_dir(a.output);
  const fs::path dir(a.output);

  ProgressionArgs pa;
  pa.log = a.log;
  pa.report = a.report;
  write_progression(progression_input(pa), a.output);

  const auto [emin, emax] = report_interval(read_json(a.report), a.report);
  const ReadResult in_read = read_mesh(a.input), out_read = read_mesh(a.remeshed);
  write_histogram(out_read.soup, emin, emax, 60, stem(a.remeshed), (dir / "histogram.svg").string());
  write_histogram(in_read.soup, emin, emax, 60, stem(a.input), (dir / "histogram-input.svg").string());

  // Feature edges the files carry (remesh --write-features) are drawn as feature lines.
  const plot::RenderMesh in_mesh = render_mesh_of(in_read, true), out_mesh = render_mesh_of(out_read, true);
  const std::vector<Image> panels = render_panels({&in_mesh, &out_mesh}, a.view, options);
  const std::string before = (dir / "render-input.png").string(), after = (dir / "render-remeshed.png").string(),
                    both = (dir / "render-compare.png").string();
  plot::write_png(before, panels[0]);
  wrote(before);
  plot::write_png(after, panels[1]);
  wrote(after);
  plot::write_png(both, side_by_side(panels, {"input", "remeshed"}));
  wrote(both);

  if (a.dual) {
    DualLjArgs da;
    da.meshes = {a.input, a.remeshed};
    da.captions = {"input", "remeshed"};
    da.output = (dir / "dual-lj.png").string();
    da.view = a.view;
    return run_dual_lj(da);
  }
  return kExitOk;
}

}  // namespace

void register_figures(CLI::App& app, int& status) {
  CLI::App* figures = app.add_subcommand("figures",
                                         "The paper's figures: progression and histogram charts (SVG), "
                                         "renders and the dual's Lennard-Jones potential (PNG)");
  figures->require_subcommand(1);

  auto pa = std::make_shared<ProgressionArgs>();
  CLI::App* prog = figures->add_subcommand("progression",
                                           "Figs. 1/2: mean ± std edge length and short / long edge "
                                           "counts per iteration, from `evenmesh remesh --log`");
  prog->add_option("log", pa->log, "The CSV log of evenmesh remesh --log")->required();
  prog->add_option("-o,--output", pa->output,
                   "Output folder (created if missing): progression.svg, "
                   "progression-length.svg, progression-counts.svg")
      ->required();
  prog->add_option("--report", pa->report,
                   "The remesh report: the interval, and the post-processed result as the "
                   "last point");
  prog->add_option("--emin", pa->emin, "The interval's lower end (absolute), instead of / over the report's");
  prog->add_option("--emax", pa->emax, "The interval's upper end (absolute)");
  prog->add_option("--title", pa->title, "Chart title prefix (default: the input's name from the report)");
  prog->callback([pa, &status] { status = run_progression(*pa); });

  auto ha = std::make_shared<HistogramArgs>();
  CLI::App* hist = figures->add_subcommand("histogram",
                                           "Fig. 3: the edge-length histogram of a mesh with emin and "
                                           "emax marked (SVG)");
  hist->add_option("mesh", ha->mesh, "Mesh (.obj, .ply, .off, .stl)")->required();
  hist->add_option("-o,--output", ha->output, "Output .svg")->required();
  hist->add_option("--report", ha->report, "Take the (absolute) interval from this remesh report");
  hist->add_option("--emin", ha->emin, "Interval lower end (absolute unless --relative-to)");
  hist->add_option("--emax", ha->emax, "Interval upper end (absolute unless --relative-to)");
  hist->add_option("--relative-to", ha->relative_to,
                   "--emin/--emax are factors of the reference mesh's mean edge "
                   "length or bounding-box diagonal")
      ->transform(relative_to_choice());
  hist->add_option("--reference", ha->reference,
                   "The mesh --relative-to refers to (default: the histogram's mesh; "
                   "give the remesh input to match evenmesh remesh)");
  hist->add_option("--bins", ha->bins, "About this many bins (bin edges fall on emin and emax)")->capture_default_str();
  hist->add_option("--title", ha->title, "Chart title (default: the mesh's name)");
  hist->callback([ha, &status] { status = run_histogram(*ha); });

  auto ra = std::make_shared<RenderArgs>();
  CLI::App* rend = figures->add_subcommand("render",
                                           "Figs. 4-6: shaded render with wireframe (PNG); several meshes "
                                           "go side by side at the same scale");
  rend->add_option("meshes", ra->meshes, "One or more meshes (for example the input and the remeshed output)")
      ->required();
  rend->add_option("-o,--output", ra->output, "Output .png")->required();
  rend->add_option("--caption", ra->captions, "A caption under each panel, in order (repeat the option)");
  rend->add_flag("--no-features", ra->no_features,
                 "Do not draw the files' feature edges (OBJ 'l' lines, a PLY 'edge' "
                 "element, as remesh --write-features writes them), which are drawn as red lines otherwise");
  add_view_options(rend, ra->view);
  rend->callback([ra, &status] { status = run_render(*ra); });

  auto da = std::make_shared<DualLjArgs>();
  CLI::App* dual = figures->add_subcommand("dual-lj",
                                           "Fig. 7: the dual mesh coloured by the per-atom Lennard-Jones "
                                           "potential, with a colour bar (PNG)");
  dual->add_option("meshes", da->meshes, "One or more triangle meshes (2-manifold); their duals go side by side")
      ->required();
  dual->add_option("-o,--output", da->output, "Output .png")->required();
  dual->add_option("--caption", da->captions, "A name for each panel, in order (default: the file names)");
  dual->add_option("--bond", da->bond,
                   "Length scale: mean-edge (the mesh scaled to a mean edge of 2.25, as "
                   "`evenmesh dual`), lj-minimum (each dual's mean bond at 2^(1/6) sigma), "
                   "none (the file's units), or a mean bond length")
      ->capture_default_str();
  dual->add_option("--range", da->range,
                   "LOW,HIGH: the potentials at the ends of the colour bar (default: the "
                   "lowest and highest over all meshes)");
  dual->add_option("--epsilon", da->lj.epsilon, "Lennard-Jones well depth")->capture_default_str();
  dual->add_option("--sigma", da->lj.sigma, "Lennard-Jones sigma")->capture_default_str();
  dual->add_option("--cutoff", da->lj.cutoff, "Pairs closer than cutoff x sigma count")->capture_default_str();
  dual->add_flag("--circumcenter", da->circumcenter, "Dual vertices at circumcentres (default: centroids)");
  add_view_options(dual, da->view);
  dual->callback([da, &status] { status = run_dual_lj(*da); });

  auto aa = std::make_shared<AllArgs>();
  CLI::App* all = figures->add_subcommand("all",
                                          "Every figure for one remesh run: progression, histograms, renders "
                                          "(input, output, side by side) and optionally the dual");
  all->add_option("--input", aa->input, "The remesh input mesh")->required();
  all->add_option("--remeshed", aa->remeshed, "The remesh output mesh")->required();
  all->add_option("--log", aa->log, "The remesh --log CSV")->required();
  all->add_option("--report", aa->report, "The remesh --report JSON")->required();
  all->add_option("-o,--output", aa->output, "Output folder (created if missing)")->required();
  all->add_flag("--dual", aa->dual, "Also the dual Lennard-Jones figure (dual-lj.png)");
  add_view_options(all, aa->view);
  all->callback([aa, &status] { status = run_all(*aa); });
}

}  // namespace evenmesh::cli
