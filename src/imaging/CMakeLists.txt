# imaging: fluoroscopy processing (Frangi vesselness, wire map, stent separation, hulls,
# markers). ITK (Hessian filters) is confined to vesselness.cpp, which sees no Eigen;
# OpenCV (morphology, labelling, hulls, drawing) stays inside the other .cpp files.
find_package(ITK 5 REQUIRED COMPONENTS ITKCommon ITKImageFeature ITKImageFilterBase ITKSmoothing)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)  # rings fitted in parallel
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
file(GLOB _imaging_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
evar_add_module(imaging
  SOURCES ${_imaging_sources}
  PUBLIC_DEPS evar::core evar::carm evar::device
  PRIVATE_DEPS ${ITK_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(evar_imaging SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
