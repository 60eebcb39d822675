// Camelhead remeshed with its creases kept: shared by the feature tests and the whole-model tier.
#pragma once

#include "engine/io/mesh_io.h"
#include "engine/mesh/build.h"
#include "engine/remesh/remesh.h"
#include "engine/stats/edge_stats.h"
#include "tests/support/check.h"
#include "tests/support/shapes.h"

#include <gtest/gtest.h>

namespace evenmesh::test {

/// Camelhead remeshed with 60° creases at the interval `--relative-to bbox-diagonal --emin A --emax B` gives
/// (the factors as given: a product such as 0.8 · 0.005 rounds differently, and the run with it); checks
/// that the result is valid and inside the interval. With the detection rules these tests were written
/// against (pieces from 5·emax, rough flanks or not): the default rules keep less of the camel's creases
/// (its lip is a rough fold), and the cases below are about what the stages do with kept ones.
inline RemeshResult camelhead_with_creases(double emin_factor, double emax_factor) {
  const Mesh input = build_mesh(read_mesh(data_dir() / "camelhead.off").soup).mesh;
  const double diagonal = bbox_diagonal(input);
  RemeshOptions options;
  options.emin = emin_factor * diagonal;
  options.emax = emax_factor * diagonal;
  options.features.detect = true;
  options.features.angle = 60;
  options.features.min_curve_length = 5 * options.emax;
  options.features.max_flank_angle = 180;
  RemeshResult r = remesh(input, options);
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(edge_length_stats(r.mesh, options.emin, options.emax).bad(), 0u);
  return r;
}

}  // namespace evenmesh::test
