# packfoam::lbm — voxelised packings on a D3Q19 lattice: collision operators, kernels,
# bounce-back walls, body-force drive and Darcy permeability; app lbmPermeability.
file(GLOB lbm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(packfoam_lbm ${lbm_sources})
add_library(packfoam::lbm ALIAS packfoam_lbm)
target_include_directories(packfoam_lbm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(packfoam_lbm
  PUBLIC packfoam::core OpenMP::OpenMP_CXX
  PRIVATE packfoam_warnings packfoam_native)

add_executable(lbmPermeability apps/lbmPermeability.cpp)
target_link_libraries(lbmPermeability PRIVATE packfoam::lbm packfoam_warnings)

# bench/Lbm*Bench.cpp are globbed by bench/CMakeLists.txt after this folder is processed; link
# them to this library once every directory is configured.
function(packfoam_link_lbm_benchmarks)
  foreach(name LbmBench)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE packfoam::lbm)
    endif()
  endforeach()
endfunction()
if(PACKFOAM_BUILD_BENCH)
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL packfoam_link_lbm_benchmarks)
endif()
