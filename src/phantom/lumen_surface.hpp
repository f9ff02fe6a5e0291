#pragma once
// The lumen wall as a watertight triangle surface: the vessel tree's smooth-union distance
// field sampled on a regular grid, contoured at 0 with VTK flying edges, then decimated.
#include "core/mesh.hpp"
#include "phantom/anatomy.hpp"

namespace evar::phantom {

struct LumenMeshParams {
  double grid_spacing_mm = 0.8;   ///< voxel size of the sampled distance field (0.8 mm: ~1 s incl. decimation)
  int target_triangles = 40000;   ///< decimate to about this many (0 = keep all)
};

/// Contours `tree` into a closed surface in the world frame (LPS, mm), triangles counter-
/// clockwise seen from outside, one connected component. Inlet and outlets are capped by
/// planes. Vertices lie within about one grid spacing of the analytic wall (tree.sdf = 0).
/// Throws evar::Error naming the tube and point (`tubes[i].points_mm[j]`) for a tree that
/// cannot be sampled: no tubes, < 2 points, a radius count ≠ point count, non-finite
/// points, radii ≤ 0, a capped end without direction, or a grid above 2^31 voxels.
TriangleMesh lumen_surface(const VesselTree& tree, const LumenMeshParams& params = {});

}  // namespace evar::phantom
