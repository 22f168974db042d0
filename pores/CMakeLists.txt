# packfoam::pores — the pore space of a packing: CGAL regular triangulation, pore bodies and
# throats, percolation (r_min), geodesic tortuosity, a pore-network permeability (Eigen), the
# voxelisation of a closed STL surface; app poreNetwork.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

file(GLOB pores_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(packfoam_pores ${pores_sources})
add_library(packfoam::pores ALIAS packfoam_pores)
target_include_directories(packfoam_pores PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# CGAL and Eigen stay private: the public headers use only core types, so users of the
# library do not pay CGAL's compile time.
target_link_libraries(packfoam_pores
  PUBLIC packfoam::core
  PRIVATE CGAL::CGAL Eigen3::Eigen packfoam_warnings)

add_executable(poreNetwork apps/poreNetwork.cpp)
target_link_libraries(poreNetwork PRIVATE packfoam::pores packfoam_warnings)

