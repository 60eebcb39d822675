// The helpers the figures modes share: files, the report's interval, the view options, panels.
#include "tools/cli/figures/figures.h"

namespace evenmesh::cli::figures {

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
Image side_by_side(const std::vector<Image>& panels, const std::vector<std::string>& captions, int extra_right) {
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

}  // namespace evenmesh::cli::figures
