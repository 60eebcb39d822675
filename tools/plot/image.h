#pragma once
// An 8-bit RGB raster for the rendered figures, with the few drawing primitives the figures need (filled
// rectangles, copying one image into another, text in a built-in 5x7 pixel font) and PNG encoding.
// Re-entrant, no global state; Image values are plain data.
// Design: docs/figures.md, "How the figures are drawn".

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace evenmesh::plot {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class Image {
 public:
  Image() = default;
  /// A width x height image filled with `fill`. Throws InputError when a side is < 1 or the image would
  /// exceed 2^28 pixels.
  Image(int width, int height, Rgb fill = {255, 255, 255});

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  /// Row-major RGB bytes, 3 per pixel, rows top to bottom.
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return bytes_; }

  [[nodiscard]] Rgb at(int x, int y) const;
  /// Sets one pixel; coordinates outside the image are ignored (so shapes may be clipped by the border).
  void set(int x, int y, Rgb c);

  /// Fills [x0, x1) x [y0, y1), clipped to the image.
  void fill_rect(int x0, int y0, int x1, int y1, Rgb c);
  /// Copies `src` with its top-left corner at (x, y), clipped to this image.
  void blit(const Image& src, int x, int y);
  /// The part [x0, x1) x [y0, y1) (clipped to the image; at least one pixel).
  [[nodiscard]] Image crop(int x0, int y0, int x1, int y1) const;
  /// Draws `text` with its top-left corner at (x, y) in the built-in 5x7 font, each font pixel `scale` x
  /// `scale` pixels, glyphs 6 font pixels apart. The font covers digits, letters, space and
  /// . , - + = ( ) / : % _ < >; lower case letters are drawn as upper case, any other character as a box.
  /// Returns the width drawn in pixels.
  int draw_text(int x, int y, std::string_view text, Rgb c, int scale = 1);

  friend bool operator==(const Image&, const Image&) = default;

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> bytes_;
};

/// The smallest rectangle [x0, x1) x [y0, y1) holding every pixel that differs from `background`, as
/// {x0, y0, x1, y1}; {0, 0, 0, 0} when there is none.
[[nodiscard]] std::array<int, 4> content_bounds(const Image& image, Rgb background);

/// Width in pixels of `text` as draw_text draws it.
[[nodiscard]] int text_width(std::string_view text, int scale = 1);
/// Height in pixels of one line of text as draw_text draws it.
[[nodiscard]] inline int text_height(int scale = 1) { return 7 * scale; }

/// The image as a PNG file in memory (stb_image_write, default compression). Throws Error on failure.
[[nodiscard]] std::string encode_png(const Image& image);

/// Writes the image as a PNG through a temporary file and an atomic rename (evenmesh::write_file_atomically).
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace evenmesh::plot
