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

struct Grid {
  Vec3 origin;
  double h = 0.5;
  std::array<int, 3> n{0, 0, 0};
  std::vector<float> f;
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n[1]) * k);
  }
};

// Voxel index range [lo, hi] covering the box [a, b] (mm), clamped to the grid.
void index_range(const Grid& g, const Vec3& a, const Vec3& b, std::array<int, 3>& lo, std::array<int, 3>& hi) {
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(0, static_cast<int>(std::floor((a[d] - g.origin[d]) / g.h)));
    hi[d] = std::min(g.n[d] - 1, static_cast<int>(std::ceil((b[d] - g.origin[d]) / g.h)));
  }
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
  std::array<int, 3> lo{}, hi{};
  index_range(g, blo, bhi, lo, hi);
  const int nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1, nz = hi[2] - lo[2] + 1;
  std::vector<float> local(static_cast<std::size_t>(nx) * ny * nz, static_cast<float>(band));
  const auto lidx = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i - lo[0]) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j - lo[1]) + static_cast<std::size_t>(ny) * (k - lo[2]));
  };
  for (std::size_t s = 0; s + 1 < P.size(); ++s) {
    const double rmax = std::max(R[s], R[s + 1]) + band;
    std::array<int, 3> a{}, b{};
    index_range(g, P[s].cwiseMin(P[s + 1]) - Vec3::Constant(rmax), P[s].cwiseMax(P[s + 1]) + Vec3::Constant(rmax), a, b);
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
    std::array<int, 3> a{}, b{};
    index_range(g, end - Vec3::Constant(reach), end + Vec3::Constant(reach), a, b);
    for (int d = 0; d < 3; ++d) {  // stay inside this tube's local box
      a[d] = std::max(a[d], lo[d]);
      b[d] = std::min(b[d], hi[d]);
    }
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
  Grid g;
  g.h = params.grid_spacing_mm;
  const double band = std::max(3.0, 3.0 * g.h) + tree.fillet_mm;
  auto [lo, hi] = tree.bounds();
  lo -= Vec3::Constant(2.0 * g.h);
  hi += Vec3::Constant(2.0 * g.h);
  g.origin = lo;
  for (int d = 0; d < 3; ++d) g.n[d] = static_cast<int>(std::ceil((hi[d] - lo[d]) / g.h)) + 1;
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
