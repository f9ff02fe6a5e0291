#include "phantom/lumen_surface.hpp"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkQuadricDecimation.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "io/detail/vtk_mesh.hpp"

namespace evar::phantom {
namespace {

// An inclusive voxel index box; empty when hi < lo on some axis.
struct IndexBox {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};
};

struct Grid {
  Vec3 origin;
  double h = 0.5;
  std::array<int, 3> n{0, 0, 0};
  std::vector<float> f;
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * k);
  }
  IndexBox all() const { return {{0, 0, 0}, {n[0] - 1, n[1] - 1, n[2] - 1}}; }
};

// Voxel index box covering the world box [a, b] (mm), clipped to `within`.
IndexBox index_range(const Grid& g, const Vec3& a, const Vec3& b, const IndexBox& within) {
  IndexBox r;
  for (int d = 0; d < 3; ++d) {
    r.lo[d] = std::max(within.lo[d], static_cast<int>(std::floor((a[d] - g.origin[d]) / g.h)));
    r.hi[d] = std::min(within.hi[d], static_cast<int>(std::ceil((b[d] - g.origin[d]) / g.h)));
  }
  return r;
}

// Narrow-band distance field of one tube, blended into the grid with a smooth union.
void add_tube(Grid& g, const Tube& tube, double band, double fillet) {
  const auto& P = tube.points_mm;
  const auto& R = tube.radius_mm;
  Vec3 blo = Vec3::Constant(std::numeric_limits<double>::infinity()), bhi = -blo;
  for (std::size_t i = 0; i < P.size(); ++i) {
    blo = blo.cwiseMin(P[i] - Vec3::Constant(R[i] + band));
    bhi = bhi.cwiseMax(P[i] + Vec3::Constant(R[i] + band));
  }
  // Every voxel within `band` of the tube is in this box: a sphere along a segment, padded
  // by `band`, lies between its end points' padded cubes (centre and radius are linear).
  const IndexBox box = index_range(g, blo, bhi, g.all());
  const auto& lo = box.lo;
  const auto& hi = box.hi;
  const int nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  std::vector<float> local(static_cast<std::size_t>(nx) * ny * nz, static_cast<float>(band));
  const auto lidx = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i - lo[0]) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j - lo[1]) + static_cast<std::size_t>(ny) * (k - lo[2]));
  };
  for (std::size_t s = 0; s + 1 < P.size(); ++s) {
    const double rmax = std::max(R[s], R[s + 1]) + band;
    // Padding both ends by the larger radius reaches past the tube's box where the tube
    // widens away from its extreme point (a narrow lowest end under a wide segment): those
    // voxels are farther than `band` and `local` does not hold them, so clip to the box.
    const IndexBox seg = index_range(g, P[s].cwiseMin(P[s + 1]) - Vec3::Constant(rmax),
                                     P[s].cwiseMax(P[s + 1]) + Vec3::Constant(rmax), box);
    const auto& a = seg.lo;
    const auto& b = seg.hi;
    const Vec3 ab = P[s + 1] - P[s];
    const double len2 = std::max(ab.squaredNorm(), 1e-12);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) {
          const Vec3 x = g.origin + g.h * Vec3(i, j, k);
          const double t = std::clamp((x - P[s]).dot(ab) / len2, 0.0, 1.0);
          const double d = (x - P[s] - t * ab).norm() - ((1.0 - t) * R[s] + t * R[s + 1]);
          float& v = local[lidx(i, j, k)];
          if (d < v) v = static_cast<float>(d);
        }
  }
  // Inlet/outlet planes, applied only near that end (curved tubes may pass the plane elsewhere).
  const auto cap = [&](const Vec3& end, const Vec3& out, double r) {
    const double reach = r + band + 2.0;
    const IndexBox near = index_range(g, end - Vec3::Constant(reach), end + Vec3::Constant(reach), box);
    const auto& a = near.lo;
    const auto& b = near.hi;
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) {
          const Vec3 x = g.origin + g.h * Vec3(i, j, k);
          if ((x - end).norm() > reach) continue;
          float& v = local[lidx(i, j, k)];
          v = std::max(v, static_cast<float>((x - end).dot(out)));
        }
  };
  if (tube.capped_start) cap(P.front(), (P.front() - P[1]).normalized(), R.front());
  if (tube.capped_end) cap(P.back(), (P.back() - P[P.size() - 2]).normalized(), R.back());
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        float& v = g.f[g.index(i, j, k)];
        v = static_cast<float>(smooth_min(v, local[lidx(i, j, k)], fillet));
      }
}

// The tree must be sampleable: finite points, positive radii, ≥ 2 points per tube, and a
// direction at each capped end (its plane's normal).
void validate_tree(const VesselTree& tree) {
  require(!tree.tubes.empty(), "lumen: expected a vessel tree with at least one tube, found none");
  require(std::isfinite(tree.fillet_mm) && tree.fillet_mm >= 0.0, "lumen: fillet_mm: expected a finite value >= 0, found ",
          tree.fillet_mm);
  for (std::size_t t = 0; t < tree.tubes.size(); ++t) {
    const Tube& tube = tree.tubes[t];
    const auto& P = tube.points_mm;
    const std::string where = cat("lumen: tubes[", t, "] (\"", tube.name, "\")");
    require(P.size() >= 2, where, ": expected at least 2 centre points, found ", P.size());
    require(tube.radius_mm.size() == P.size(), where, ": expected one radius per point (", P.size(), "), found ",
            tube.radius_mm.size());
    for (std::size_t i = 0; i < P.size(); ++i) {
      require(P[i].allFinite(), where, ".points_mm[", i, "]: expected finite coordinates, found (", P[i].x(), ", ",
              P[i].y(), ", ", P[i].z(), ")");
      require(std::isfinite(tube.radius_mm[i]) && tube.radius_mm[i] > 0.0, where, ".radius_mm[", i,
              "]: expected a finite radius > 0 mm, found ", tube.radius_mm[i]);
    }
    require(!tube.capped_start || P[0] != P[1], where,
            ": capped start: expected points_mm[0] and [1] distinct (the inlet plane's normal), found both at (",
            P[0].x(), ", ", P[0].y(), ", ", P[0].z(), ")");
    const std::size_t m = P.size() - 1;
    require(!tube.capped_end || P[m] != P[m - 1], where, ": capped end: expected points_mm[", m - 1, "] and [", m,
            "] distinct (the outlet plane's normal), found both at (", P[m].x(), ", ", P[m].y(), ", ", P[m].z(), ")");
  }
}

TriangleMesh to_mesh(vtkPolyData* poly) {
  // Flying edges + triangle filter + decimation give triangles only; from_vtk checks it.
  TriangleMesh mesh = io::detail::from_vtk(poly, "phantom: lumen surface");
  const Eigen::Index t = mesh.num_triangles();
  // Orientation: counter-clockwise from outside ⇔ positive enclosed volume.
  double volume6 = 0.0;
  for (Eigen::Index f = 0; f < t; ++f) {
    const Vec3 a = mesh.vertices.row(mesh.triangles(f, 0)), b = mesh.vertices.row(mesh.triangles(f, 1)),
               c = mesh.vertices.row(mesh.triangles(f, 2));
    volume6 += a.dot(b.cross(c));
  }
  if (volume6 < 0.0) mesh.triangles.col(1).swap(mesh.triangles.col(2));
  return mesh;
}

}  // namespace

TriangleMesh lumen_surface(const VesselTree& tree, const LumenMeshParams& params) {
  require_positive(params.grid_spacing_mm, "lumen: grid_spacing_mm");
  require(params.target_triangles >= 0, "lumen: target_triangles: expected >= 0, found ", params.target_triangles);
  validate_tree(tree);
  Grid g;
  g.h = params.grid_spacing_mm;
  const double band = std::max(3.0, 3.0 * g.h) + tree.fillet_mm;
  auto [lo, hi] = tree.bounds();
  lo -= Vec3::Constant(2.0 * g.h);
  hi += Vec3::Constant(2.0 * g.h);
  g.origin = lo;
  // At most 2^31 voxels (8 GiB of floats, int indices per axis): an aortic tree takes about
  // 5 M at 0.8 mm, so more means a wrong unit or a stray point.
  const Vec3 cells = ((hi - lo) / g.h).array().ceil() + 1.0;
  require(cells.prod() <= 0x1p31, "lumen: the tree's bounding box of ", hi.x() - lo.x(), " x ", hi.y() - lo.y(), " x ",
          hi.z() - lo.z(), " mm at grid_spacing_mm = ", g.h, " needs ", cells.prod(), " voxels; expected at most 2^31");
  for (int d = 0; d < 3; ++d) g.n[d] = static_cast<int>(cells[d]);
  g.f.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2], static_cast<float>(band));
  for (const Tube& t : tree.tubes) add_tube(g, t, band, tree.fillet_mm);
  // The grid's outer layer stays outside, so the contour is closed.
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        if (i == 0 || j == 0 || k == 0 || i == g.n[0] - 1 || j == g.n[1] - 1 || k == g.n[2] - 1)
          g.f[g.index(i, j, k)] = static_cast<float>(band);

  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(g.n[0], g.n[1], g.n[2]);
  image->SetSpacing(g.h, g.h, g.h);
  image->SetOrigin(g.origin.x(), g.origin.y(), g.origin.z());
  auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  scalars->SetNumberOfComponents(1);
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(g.f.size()));
  std::copy(g.f.begin(), g.f.end(), scalars->GetPointer(0));
  image->GetPointData()->SetScalars(scalars);

  auto contour = vtkSmartPointer<vtkFlyingEdges3D>::New();
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  auto largest = vtkSmartPointer<vtkPolyDataConnectivityFilter>::New();
  largest->SetInputConnection(contour->GetOutputPort());
  largest->SetExtractionModeToLargestRegion();
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputConnection(largest->GetOutputPort());
  tri->Update();
  vtkPolyData* out = tri->GetOutput();
  const vtkIdType ntri = out->GetNumberOfPolys();
  require(ntri > 0, "lumen: the distance field has no zero level set (tree of ", tree.tubes.size(), " tubes)");
  vtkSmartPointer<vtkPolyData> result = out;
  if (params.target_triangles > 0 && ntri > params.target_triangles) {
    auto dec = vtkSmartPointer<vtkQuadricDecimation>::New();
    dec->SetInputData(out);
    dec->SetTargetReduction(1.0 - static_cast<double>(params.target_triangles) / static_cast<double>(ntri));
    dec->VolumePreservationOn();
    dec->Update();
    result = dec->GetOutput();
  }
  return to_mesh(result);
}

}  // namespace evar::phantom
