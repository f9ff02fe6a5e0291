# phantom: synthetic AAA cases (anatomy, lumen surface, ground-truth deployment, rendered
# fluoroscopy). VTK (flying edges, decimation) and nlohmann_json stay inside the .cpp files.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)  # stents deployed in parallel
file(GLOB _phantom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
evar_add_module(phantom
  SOURCES ${_phantom_sources}
  PUBLIC_DEPS evar::core evar::carm evar::device evar::io evar::fem evar::geometry
  PRIVATE_DEPS ${VTK_LIBRARIES} nlohmann_json::nlohmann_json TBB::tbb)
