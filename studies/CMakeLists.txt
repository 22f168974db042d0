# packfoam::study — studies over many cases: the representative elementary volume (revDict:
# box sizes x seeds, one packFoam case each, resumed on rerun; mean, spread and the REV verdict;
# rev.json, rev.md, a gnuplot picture); app revStudy. The library knows only core: the app hands
# it the generator and the LBM as callbacks.
file(GLOB study_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(packfoam_study ${study_sources})
add_library(packfoam::study ALIAS packfoam_study)
target_include_directories(packfoam_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(packfoam_study PUBLIC packfoam::core PRIVATE packfoam_warnings)

add_executable(revStudy apps/revStudy.cpp)
# The app joins the modules: packSpheres and lbmPermeability run in-process on each case.
target_link_libraries(revStudy PRIVATE packfoam::study packfoam::generator packfoam::lbm packfoam::pores packfoam_warnings)
