#pragma once
// The true lumen of a phantom as a contact domain for fem: the analytic signed distance of
// the vessel tree (smooth union of capsule-chain tubes with inlet/outlet caps), with exact
// gradient. The triangle surface written to lumen.vtp is this field's zero level contoured
// on a grid, so deploying against the analytic field deploys against the true wall (the
// written surface is within a fraction of a millimetre of it, see lumen_surface.hpp).
//
// Queries first look at the tube segments registered in a uniform grid cell around the
// point (segments within their radius + `reach_mm` that can be their tube's nearest
// somewhere in the cell), so a query near the wall costs O(segments nearby); farther than
// reach_mm outside, all segments are used (exact, slow, rare).
#include <array>
#include <vector>

#include "geometry/signed_distance.hpp"
#include "phantom/anatomy.hpp"

namespace evar::phantom {

class TreeDomain final : public geometry::SignedDistanceDomain {
public:
  /// `tree` is copied. reach_mm > fillet: the distance band in which phi is exact outside.
  explicit TreeDomain(const VesselTree& tree, double reach_mm = 6.0);
  double value(const Vec3& x_mm) const override;
  /// phi, its exact gradient, and as Hessian the curvature of the nearest capsule's
  /// distance, (I − n nᵀ − ê êᵀ) / d on the cylinder part (ê its axis) or (I − n nᵀ) / d at
  /// an end ball, blended like the gradient: positive semi-definite (Gauss–Newton style).
  geometry::DistanceSample sample(const Vec3& x_mm) const override;

private:
  struct Segment {
    Vec3 a, b;
    double ra, rb;
    int tube;
  };
  struct Cap {
    Vec3 point, normal;  ///< outward
    double reach;        ///< applied within this distance of the point
  };
  geometry::DistanceSample evaluate(const Vec3& x, bool derivatives) const;
  geometry::DistanceSample evaluate_over(const Vec3& x, bool derivatives, const std::vector<int>& candidates) const;
  int cell_index(const Vec3& x) const;
  /// The capsule's value f = distance to the segment − interpolated radius (mm).
  static double capsule_value(const Segment& g, const Vec3& x);
  /// Drops from every cell the segments that cannot be their tube's nearest in that cell.
  void prune_cells();

  std::vector<Segment> segments_;
  std::vector<std::vector<Cap>> caps_;  ///< per tube
  int tubes_ = 0;
  double fillet_ = 0.0, reach_ = 0.0, cell_ = 2.0;
  Vec3 origin_ = Vec3::Zero();
  std::array<int, 3> n_{0, 0, 0};
  std::vector<std::vector<int>> cells_;  ///< segment indices per cell
  std::vector<int> all_;                 ///< every segment, for points beyond the reach
};

}  // namespace evar::phantom
