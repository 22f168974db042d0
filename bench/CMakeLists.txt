# Benchmarks (not tests): results go to docs/benchmarks.md; see bench/README.md.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE packfoam::generator benchmark::benchmark packfoam_native)
endforeach()
