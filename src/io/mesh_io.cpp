// VTK adapter for meshes: reading/writing .vtp and .stl, VMTK centerlines, polylines.
#include "io/mesh_io.hpp"

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/detail/vtk_mesh.hpp"

namespace evar::io {
namespace {

template <class T>
using Ptr = vtkSmartPointer<T>;

/// Collects VTK error/warning messages of one algorithm instead of printing them, so that
/// they end up in the evar::Error (and nothing is printed to stderr behind our back).
class MessageCollector : public vtkCommand {
public:
  static MessageCollector* New() { return new MessageCollector; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent && data) errors += (errors.empty() ? "" : "; ") + trim(static_cast<const char*>(data));
  }
  std::string errors;

private:
  // VTK prefixes "ERROR: In <source>, line N\n<class> (<address>): "; keep the message.
  static std::string trim(std::string s) {
    if (const auto at = s.find("): "); at != std::string::npos) s = s.substr(at + 3);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    return s;
  }
};

Ptr<MessageCollector> collect_messages(vtkObject* algorithm) {
  auto collector = Ptr<MessageCollector>::New();
  algorithm->AddObserver(vtkCommand::ErrorEvent, collector);
  algorithm->AddObserver(vtkCommand::WarningEvent, collector);
  return collector;
}

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void require_readable(const std::string& path) {
  std::error_code ec;
  require(std::filesystem::is_regular_file(path, ec), path, ": file not found (or not a regular file)");
}

Ptr<vtkPolyData> read_polydata(const std::string& path, const char* what) {
  require_readable(path);
  const std::string ext = extension(path);
  Ptr<vtkPolyData> out;
  std::string errors;
  if (ext == ".vtp") {
    auto reader = Ptr<vtkXMLPolyDataReader>::New();
    auto messages = collect_messages(reader);
    reader->SetFileName(path.c_str());
    reader->Update();
    errors = messages->errors;
    out = reader->GetOutput();
  } else if (ext == ".stl") {
    auto reader = Ptr<vtkSTLReader>::New();
    auto messages = collect_messages(reader);
    reader->SetFileName(path.c_str());
    reader->MergingOn();  // STL repeats each corner per facet; share them
    reader->Update();
    errors = messages->errors;
    out = reader->GetOutput();
  } else {
    throw Error(cat(path, ": expected a ", what, " file ending in .vtp or .stl, found extension \"", ext, '"'));
  }
  require(errors.empty(), path, ": cannot read as ", ext, ": ", errors);
  require(out && out->GetNumberOfPoints() > 0, path, ": expected a ", what, ", found no points");
  return out;
}

Ptr<vtkPoints> to_vtk_points(const std::vector<const std::vector<Vec3>*>& lists) {
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToDouble();  // keep mm coordinates exactly
  for (const auto* list : lists)
    for (const auto& p : *list) points->InsertNextPoint(p.x(), p.y(), p.z());
  return points;
}

/// One polyline cell per list, over consecutive points of to_vtk_points(lists).
Ptr<vtkCellArray> to_vtk_lines(const std::vector<const std::vector<Vec3>*>& lists) {
  auto lines = Ptr<vtkCellArray>::New();
  vtkIdType next = 0;
  for (const auto* list : lists) {
    lines->InsertNextCell(static_cast<vtkIdType>(list->size()));
    for (std::size_t i = 0; i < list->size(); ++i) lines->InsertCellPoint(next++);
  }
  return lines;
}

/// Runs a configured VTK writer, turning its error events into evar::Error.
template <class Writer>
void run_writer(Writer* writer, const std::string& path, vtkPolyData* data) {
  auto messages = collect_messages(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(data);
  const int ok = writer->Write();
  require(ok == 1 && messages->errors.empty(), path, ": cannot write: ", messages->errors);
}

void write_vtp(const std::string& path, vtkPolyData* data) {
  require(extension(path) == ".vtp", path, ": expected a file name ending in .vtp");
  auto writer = Ptr<vtkXMLPolyDataWriter>::New();
  writer->SetDataModeToBinary();  // zlib-compressed, doubles kept exactly
  run_writer(writer.Get(), path, data);
}

}  // namespace

TriangleMesh read_surface(const std::string& path) {
  const auto data = read_polydata(path, "triangle surface");
  require(data->GetNumberOfStrips() == 0, path, ": expected triangles only, found ", data->GetNumberOfStrips(),
          " triangle strips");
  require(data->GetNumberOfLines() == 0, path, ": expected triangles only, found ", data->GetNumberOfLines(), " lines");
  require(data->GetNumberOfVerts() == 0, path, ": expected triangles only, found ", data->GetNumberOfVerts(),
          " vertex cells");
  vtkCellArray* polys = data->GetPolys();
  require(polys && polys->GetNumberOfCells() > 0, path, ": expected a triangle surface, found no triangles");

  TriangleMesh mesh = detail::from_vtk(data, path);
  mesh.validate(path);
  return mesh;
}

void write_surface(const std::string& path, const TriangleMesh& mesh) {
  mesh.validate(path + " (surface to write)");
  const auto data = detail::to_vtk(mesh);

  const std::string ext = extension(path);
  if (ext == ".vtp") return write_vtp(path, data);
  require(ext == ".stl", path, ": expected a file name ending in .vtp or .stl");
  auto writer = Ptr<vtkSTLWriter>::New();
  writer->SetFileTypeToBinary();
  run_writer(writer.Get(), path, data);
}

namespace {

/// Reads a .vtp that must hold polyline cells only; `what` names the content for messages.
Ptr<vtkPolyData> read_lines_vtp(const std::string& path, const char* what) {
  require(extension(path) == ".vtp", path, ": expected a ", what, " .vtp file");
  const auto data = read_polydata(path, what);
  require(data->GetNumberOfPolys() == 0 && data->GetNumberOfStrips() == 0, path, ": expected polylines only (", what,
          "), found ", data->GetNumberOfPolys(), " polygons and ", data->GetNumberOfStrips(), " strips");
  require(data->GetLines() && data->GetLines()->GetNumberOfCells() > 0, path, ": expected at least one polyline, found none");
  return data;
}

/// The points of each polyline cell, in order.
std::vector<Polyline> lines_of(vtkPolyData* data, std::vector<std::vector<vtkIdType>>* point_ids = nullptr) {
  std::vector<Polyline> lines;
  auto ids = Ptr<vtkIdList>::New();
  vtkCellArray* cells = data->GetLines();
  cells->InitTraversal();
  while (cells->GetNextCell(ids)) {
    Polyline line;
    line.reserve(ids->GetNumberOfIds());
    if (point_ids) point_ids->emplace_back();
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double x[3];
      data->GetPoint(ids->GetId(k), x);
      line.emplace_back(x[0], x[1], x[2]);
      if (point_ids) point_ids->back().push_back(ids->GetId(k));
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

Centerline read_centerline(const std::string& path) {
  const auto data = read_lines_vtp(path, "VMTK centerline");
  vtkDataArray* radius = data->GetPointData()->GetArray("MaximumInscribedSphereRadius");
  require(radius != nullptr, path, ": expected the point array \"MaximumInscribedSphereRadius\" (VMTK layout), found none");
  require(radius->GetNumberOfComponents() == 1, path, ": MaximumInscribedSphereRadius: expected 1 component, found ",
          radius->GetNumberOfComponents());
  std::vector<std::vector<vtkIdType>> point_ids;
  auto lines = lines_of(data, &point_ids);
  Centerline centerline;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    CenterlinePath p;
    p.points = std::move(lines[i]);
    for (vtkIdType id : point_ids[i]) p.radius_mm.push_back(radius->GetComponent(id, 0));
    centerline.paths.push_back(std::move(p));
  }
  centerline.validate(path);
  return centerline;
}

void write_centerline(const std::string& path, const Centerline& centerline) {
  centerline.validate(path + " (centerline to write)");
  std::vector<const std::vector<Vec3>*> lists;
  auto radius = Ptr<vtkDoubleArray>::New();
  radius->SetName("MaximumInscribedSphereRadius");
  for (const auto& p : centerline.paths) {
    lists.push_back(&p.points);
    for (double r : p.radius_mm) radius->InsertNextValue(r);
  }
  auto data = Ptr<vtkPolyData>::New();
  data->SetPoints(to_vtk_points(lists));
  data->SetLines(to_vtk_lines(lists));
  data->GetPointData()->AddArray(radius);
  write_vtp(path, data);
}

void write_polylines(const std::string& path, const std::vector<Polyline>& lines, const std::string& cell_array_name,
                     const std::vector<int>& cell_values) {
  require(lines.size() == cell_values.size(), path, ": expected one ", cell_array_name, " value per polyline (",
          lines.size(), "), found ", cell_values.size());
  require(!cell_array_name.empty(), path, ": expected a name for the cell array");
  std::vector<const std::vector<Vec3>*> lists;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    require(lines[i].size() >= 2, path, ": polyline ", i, ": expected at least 2 points, found ", lines[i].size());
    for (std::size_t k = 0; k < lines[i].size(); ++k)
      require(lines[i][k].allFinite(), path, ": polyline ", i, " point ", k, " is not finite");
    lists.push_back(&lines[i]);
  }
  auto values = Ptr<vtkIntArray>::New();
  values->SetName(cell_array_name.c_str());
  for (int v : cell_values) values->InsertNextValue(v);
  auto data = Ptr<vtkPolyData>::New();
  data->SetPoints(to_vtk_points(lists));
  data->SetLines(to_vtk_lines(lists));
  data->GetCellData()->AddArray(values);
  write_vtp(path, data);
}


LabelledPolylines read_polylines(const std::string& path, const std::string& cell_array_name) {
  const auto data = read_lines_vtp(path, "polylines");
  vtkDataArray* values = data->GetCellData()->GetArray(cell_array_name.c_str());
  require(values != nullptr, path, ": expected the cell array \"", cell_array_name, "\", found none");
  LabelledPolylines out;
  out.lines = lines_of(data);
  require(values->GetNumberOfTuples() == static_cast<vtkIdType>(out.lines.size()) && values->GetNumberOfComponents() == 1,
          path, ": ", cell_array_name, ": expected one value per polyline (", out.lines.size(), "), found ",
          values->GetNumberOfTuples(), " tuples of ", values->GetNumberOfComponents());
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i) out.values.push_back(static_cast<int>(values->GetComponent(i, 0)));
  return out;
}

}  // namespace evar::io
