// XYZ atom files (see xyz.h).
#include "engine/io/xyz.h"

#include "engine/core/error.h"
#include "engine/io/io_internal.h"

#include <algorithm>

namespace evenmesh {

std::string format_xyz(std::span<const Vec3> atoms, std::string_view comment, std::string_view element) {
  const bool blank = std::any_of(element.begin(), element.end(), [](char c) { return c <= ' '; });
  if (element.empty() || blank) throw InputError("XYZ: the element symbol must be a non-empty word");
  std::string text = std::to_string(atoms.size()) + "\n";
  std::string line(comment);
  std::replace_if(
      line.begin(), line.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
  text += line + "\n";
  text.reserve(text.size() + atoms.size() * (element.size() + 3 * 25));
  char buffer[4 * 32];
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (!atoms[i].allFinite()) throw InputError("XYZ: atom " + std::to_string(i) + " has a non-finite coordinate");
    char* q = buffer;
    for (int k = 0; k < 3; ++k) {
      *q++ = ' ';
      q = detail::append_double(q, atoms[i][k]);
    }
    *q++ = '\n';
    text += element;
    text.append(buffer, std::size_t(q - buffer));
  }
  return text;
}

void write_xyz(const std::filesystem::path& path, std::span<const Vec3> atoms, std::string_view comment,
               std::string_view element) {
  write_file_atomically(path, format_xyz(atoms, comment, element));
}

}  // namespace evenmesh
