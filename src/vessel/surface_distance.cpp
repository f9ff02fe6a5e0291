#include "vessel/surface_distance.hpp"

#include <vtkGenericCell.h>
#include <vtkStaticCellLocator.h>

#include <cmath>

#include "io/detail/vtk_mesh.hpp"

namespace evar::vessel {

struct SurfaceDistance::Impl {
  vtkSmartPointer<vtkPolyData> poly;
  vtkSmartPointer<vtkStaticCellLocator> locator;
  vtkSmartPointer<vtkGenericCell> cell;
};

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->poly = io::detail::to_vtk(mesh);
  impl_->locator = vtkSmartPointer<vtkStaticCellLocator>::New();
  impl_->locator->SetDataSet(impl_->poly);
  impl_->locator->BuildLocator();
  impl_->cell = vtkSmartPointer<vtkGenericCell>::New();
}

SurfaceDistance::~SurfaceDistance() = default;

double SurfaceDistance::distance(const Vec3& p, Vec3* closest) const {
  const double x[3] = {p.x(), p.y(), p.z()};
  double c[3];
  vtkIdType cell_id;
  int sub_id;
  double d2;
  impl_->locator->FindClosestPoint(x, c, impl_->cell, cell_id, sub_id, d2);
  if (closest) *closest = Vec3(c[0], c[1], c[2]);
  return std::sqrt(d2);
}

}  // namespace evar::vessel
