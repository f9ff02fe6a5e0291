# Each bench/bench_<module>.cpp is a Google Benchmark program linked to evar::<module>.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS _benches)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^bench_" "" module ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE evar::${module} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE EVAR_SHARED_DIR="${EVAR_SHARED_DIR}" EVAR_DATA_DIR="${EVAR_DATA_DIR}")
endforeach()
# The vessel benchmarks read the shared VMTK aorta through io.
if(TARGET bench_vessel)
  target_link_libraries(bench_vessel PRIVATE evar::io)
endif()
# The imaging benchmarks render their views with the phantom module and read devices through io.
if(TARGET bench_imaging)
  target_link_libraries(bench_imaging PRIVATE evar::phantom evar::io)
endif()
