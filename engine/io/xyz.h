#pragma once
// The XYZ atom format (as read by Jmol, VMD, Avogadro, ASE, OVITO), used to export the dual ("carbon") mesh
// of a remeshed surface as atoms (docs/dual.md). Re-entrant; no global state.

#include "engine/core/types.h"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace evenmesh {

/// The XYZ text of `atoms`, all of element `element`:
///
///   <number of atoms>
///   <comment line>
///   <element> <x> <y> <z>          one line per atom
///
/// Coordinates are written in the shortest text that reads back to the same double. The comment's line breaks (CR, LF)
/// become spaces, so the file always has exactly 2 + atoms.size() lines. Throws InputError for an empty element symbol
/// or one with white space, and for a non-finite coordinate (naming the atom).
std::string format_xyz(std::span<const Vec3> atoms, std::string_view comment, std::string_view element = "C");

/// Writes format_xyz(...) to `path` atomically (engine/io/mesh_io.h write_file_atomically). Throws
/// InputError as format_xyz, IoError when the file cannot be written (nothing is left behind then).
void write_xyz(const std::filesystem::path& path, std::span<const Vec3> atoms, std::string_view comment,
               std::string_view element = "C");

}  // namespace evenmesh
