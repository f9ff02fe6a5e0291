# vessel: CT → lumen surface → centerline with maximum-inscribed-sphere radius.
# Volume algorithms (region growing, geodesic distances, distance transforms) are small
# grid codes of our own on plain arrays; VTK does iso-surfaces, smoothing and closest-point
# queries. VTK stays inside the .cpp files; public headers use core types only.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore)

file(GLOB _vessel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
evar_add_module(vessel
  SOURCES ${_vessel_sources}
  PUBLIC_DEPS evar::core
  PRIVATE_DEPS evar::io ${VTK_LIBRARIES})
