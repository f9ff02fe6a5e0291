#include "io/detail/vtk_mesh.hpp"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>

#include <cmath>

#include "core/error.hpp"

namespace evar::io::detail {

vtkSmartPointer<vtkPolyData> to_vtk(const TriangleMesh& mesh) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.num_vertices());
  for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i)
    points->SetPoint(i, mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateExact(mesh.num_triangles(), 3 * mesh.num_triangles());
  for (Eigen::Index t = 0; t < mesh.num_triangles(); ++t) {
    const vtkIdType ids[3] = {mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  return poly;
}

TriangleMesh from_vtk(vtkPolyData* poly, const std::string& where) {
  TriangleMesh mesh;
  const vtkIdType n_points = poly->GetNumberOfPoints();
  mesh.vertices.resize(n_points, 3);
  for (vtkIdType i = 0; i < n_points; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    require(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]), where, ": point ", i,
            " is not finite (", p[0], ", ", p[1], ", ", p[2], ")");
    mesh.vertices.row(i) << p[0], p[1], p[2];
  }
  vtkCellArray* polys = poly->GetPolys();
  if (!polys) return mesh;
  mesh.triangles.resize(polys->GetNumberOfCells(), 3);
  auto ids = vtkSmartPointer<vtkIdList>::New();
  polys->InitTraversal();
  for (Eigen::Index t = 0; polys->GetNextCell(ids); ++t) {
    require(ids->GetNumberOfIds() == 3, where, ": expected triangles only, found polygon ", t, " with ",
            ids->GetNumberOfIds(), " corners");
    for (int k = 0; k < 3; ++k) mesh.triangles(t, k) = static_cast<int>(ids->GetId(k));
  }
  return mesh;
}

}  // namespace evar::io::detail
