#include "vessel/surface_extraction.hpp"

#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "core/error.hpp"
#include "io/detail/vtk_mesh.hpp"

namespace evar::vessel {

TriangleMesh isosurface(const Image3D& field, double level) {
  require(!field.empty() && field.voxels.size() == static_cast<std::size_t>(field.size[0]) * field.size[1] * field.size[2],
          "isosurface: expected a volume of ", field.size[0], "x", field.size[1], "x", field.size[2], " voxels, found ",
          field.voxels.size(), " values");
  // Flying edges in index space (spacing 1, origin 0); the affine map to world is applied
  // to the points afterwards, so any direction matrix is honoured.
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(field.size[0], field.size[1], field.size[2]);
  auto values = vtkSmartPointer<vtkFloatArray>::New();
  values->SetNumberOfTuples(static_cast<vtkIdType>(field.voxels.size()));
  for (std::size_t i = 0; i < field.voxels.size(); ++i) values->SetValue(static_cast<vtkIdType>(i), field.voxels[i]);
  image->GetPointData()->SetScalars(values);
  auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
  fe->SetInputData(image);
  fe->SetValue(0, level);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->Update();
  TriangleMesh mesh = io::detail::from_vtk(fe->GetOutput(), "isosurface");
  require(mesh.num_triangles() > 0, "isosurface: no surface at level ", level, " (field range does not cross it)");
  const Mat3 a = field.direction * field.spacing_mm.asDiagonal();
  for (Eigen::Index i = 0; i < mesh.num_vertices(); ++i)
    mesh.vertices.row(i) = (field.origin_mm + a * mesh.vertices.row(i).transpose()).transpose();
  // Flying edges orients triangles towards f < level in index space; a reflecting
  // index→world map (det < 0) reverses that.
  const bool flip = a.determinant() < 0.0;
  if (flip) mesh.triangles.col(1).swap(mesh.triangles.col(2));
  return mesh;
}

TriangleMesh smooth_surface(const TriangleMesh& mesh, int iterations, double passband) {
  require(iterations > 0 && passband > 0.0 && passband < 2.0, "smooth_surface: expected iterations > 0 and passband in (0, 2), found ",
          iterations, " and ", passband);
  auto ws = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
  ws->SetInputData(io::detail::to_vtk(mesh));
  ws->SetNumberOfIterations(iterations);
  ws->SetPassBand(passband);
  ws->NormalizeCoordinatesOn();  // numerically stable for mm-sized data
  ws->BoundarySmoothingOff();
  ws->FeatureEdgeSmoothingOff();
  ws->NonManifoldSmoothingOn();
  ws->Update();
  return io::detail::from_vtk(ws->GetOutput(), "smooth_surface");  // same cells, moved points
}

}  // namespace evar::vessel
