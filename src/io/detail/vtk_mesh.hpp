#pragma once
// Internal to the modules that already link VTK (io, vessel, phantom): TriangleMesh <->
// vtkPolyData, the one adapter at the VTK boundary. Public headers must not include it.
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <string>

#include "core/mesh.hpp"

namespace evar::io::detail {

/// Double-precision points and one triangle cell per row of `mesh.triangles`.
vtkSmartPointer<vtkPolyData> to_vtk(const TriangleMesh& mesh);

/// The triangles of `poly`. A polygon cell that is not a triangle or a non-finite point is
/// an evar::Error naming `where`; other cell kinds (lines, strips) are not read — callers
/// that must reject them check first (read_surface does).
TriangleMesh from_vtk(vtkPolyData* poly, const std::string& where);

}  // namespace evar::io::detail
