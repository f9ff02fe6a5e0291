#pragma once
// Shared checks for the real VMTK aorta (../shared/data/vmtk-aorta/README.md).
#include <gtest/gtest.h>
#include <vtkCellLocator.h>
#include <vtkGenericCell.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSelectEnclosedPoints.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <string>

#include "core/mesh.hpp"
#include "io/detail/vtk_mesh.hpp"

namespace evar::test {

inline std::string aorta_file(const std::string& name) { return std::string(EVAR_SHARED_DIR) + "/data/vmtk-aorta/" + name; }

/// Inside test and exact distances by VTK, independent of vessel's own grid code.
struct VtkOracle {
  vtkSmartPointer<vtkPolyData> surface;
  vtkSmartPointer<vtkCellLocator> locator = vtkSmartPointer<vtkCellLocator>::New();
  explicit VtkOracle(const TriangleMesh& m) : surface(io::detail::to_vtk(m)) {
    locator->SetDataSet(surface);
    locator->BuildLocator();
  }
  double distance(const Vec3& p) const {
    double x[3] = {p.x(), p.y(), p.z()}, c[3], d2;
    vtkIdType cell;
    int sub;
    locator->FindClosestPoint(x, c, cell, sub, d2);
    return std::sqrt(d2);
  }
  std::vector<bool> inside(const std::vector<Vec3>& pts) const {
    auto points = vtkSmartPointer<vtkPoints>::New();
    for (const Vec3& p : pts) points->InsertNextPoint(p.x(), p.y(), p.z());
    auto query = vtkSmartPointer<vtkPolyData>::New();
    query->SetPoints(points);
    auto sel = vtkSmartPointer<vtkSelectEnclosedPoints>::New();
    sel->SetInputData(query);
    sel->SetSurfaceData(surface);
    sel->CheckSurfaceOn();
    sel->Update();
    std::vector<bool> out;
    for (std::size_t i = 0; i < pts.size(); ++i) out.push_back(sel->IsInside(static_cast<vtkIdType>(i)) != 0);
    return out;
  }
};

/// The anatomy every centerline of this aorta must show: two paths from one aortic inlet
/// (the larger end) into the two iliacs, inside the lumen, radius ≤ distance to the wall.
inline void expect_aortic_tree(const Centerline& cl, const TriangleMesh& lumen, bool check_inside) {
  ASSERT_EQ(cl.paths.size(), 2u);
  const VtkOracle oracle(lumen);
  const auto& p0 = cl.paths[0];
  const auto& p1 = cl.paths[1];
  // Same inlet; each path is centred on its own, to the ascent's tolerance (≪ 0.05 mm).
  EXPECT_LT((p0.points.front() - p1.points.front()).norm(), 0.05) << "paths must share the inlet";
  // The iliac outlets are far apart (the README: lumen radius 2.8–7.6 mm, ~84 mm long).
  EXPECT_GT((p0.points.back() - p1.points.back()).norm(), 20.0);
  // The inlet is aortic: its radius is larger than either outlet's.
  EXPECT_GT(p0.radius_mm.front(), 1.3 * std::max(p0.radius_mm.back(), p1.radius_mm.back()));
  for (const auto& path : cl.paths) {
    EXPECT_GT(path.length_mm(), 60.0);
    for (std::size_t i = 0; i < path.points.size(); ++i) {
      // The radius is the distance to the wall itself; VTK's locator agrees to 1 µm.
      ASSERT_LE(path.radius_mm[i], oracle.distance(path.points[i]) + 1e-6) << "point " << i;
      ASSERT_GT(path.radius_mm[i], 1.0) << "point " << i;  // never on the wall
    }
    if (check_inside) {
      const std::vector<bool> in = oracle.inside(path.points);
      for (std::size_t i = 0; i < in.size(); ++i) ASSERT_TRUE(in[i]) << "point " << i << " outside the lumen";
    }
  }
}

}  // namespace evar::test
