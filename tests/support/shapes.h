#pragma once
// Generated test meshes with known topology and geometry.

#include "engine/mesh/mesh.h"
#include "engine/mesh/soup.h"

#include <filesystem>

namespace evenmesh::test {

/// A planar nx-by-ny grid of squares in the z = 0 plane, each cut into two triangles; spacing h.
/// (nx+1)(ny+1) vertices, 2·nx·ny faces, one boundary loop. `alternate` flips every other diagonal,
/// which makes interior vertices valence 4 and 8 instead of all 6.
TriangleSoup grid(int nx, int ny, double h = 1.0, bool alternate = false);

/// grid(n, n) with every interior vertex moved in the plane by up to `amount` per axis (uniform, seeded).
TriangleSoup jittered_grid(int n, double amount, unsigned seed);

/// An icosahedron subdivided `levels` times (1-to-4) and pushed onto the sphere of the given radius.
/// 10·4^levels + 2 vertices, closed, genus 0.
TriangleSoup icosphere(int levels, double radius = 1.0);

/// How jittered_sphere() moves the vertices of the icosphere. Each moves by up to `amount` per axis (uniform,
/// seeded, in vertex order); the rules differ in the sphere they start from and in what follows the move.
enum class SphereJitter {
  kOnSphere,      ///< the unit sphere kept: each moved vertex is put back onto it (tangential noise)
  kUnitMeanEdge,  ///< the sphere scaled to a mean edge length of 1 first, and the moves kept (off the sphere)
};

/// icosphere(levels) with noise on every vertex, so that a stage has something to do away from any boundary.
TriangleSoup jittered_sphere(int levels, double amount, unsigned seed, SphereJitter jitter = SphereJitter::kOnSphere);

/// The same, built into a mesh.
Mesh jittered_sphere_mesh(int levels, double amount, unsigned seed, SphereJitter jitter = SphereJitter::kOnSphere);

/// A torus with nu·nv vertices, closed, genus 1.
TriangleSoup torus(int nu, int nv, double major_radius = 2.0, double minor_radius = 0.7);

/// A cylinder tube (open at both ends): two boundary loops, genus 0.
TriangleSoup tube(int nu, int nv, double radius = 1.0, double height = 2.0);

/// A closed cylinder of radius r and height h with `segments` quads around (two triangles each) and each cap
/// a fan of sliver triangles from one rim vertex (no centre vertex): 2·segments vertices, the coarse
/// CAD-export kind of input.
TriangleSoup fan_capped_cylinder(int segments, double radius = 1.0, double height = 2.0);

/// The closed axis-aligned box [0, sx] x [0, sy] x [0, sz], outward-facing, each side a grid of squares of
/// about `cell` (at least one per side) cut into two triangles. box(1, 1, 1, 1) is the 12-triangle cube.
TriangleSoup box(double sx, double sy, double sz, double cell);

/// The bundled data folder of the repository.
std::filesystem::path data_dir();

}  // namespace evenmesh::test
