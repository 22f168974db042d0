# packfoam::render — pictures for the reports drawn with VTK off screen (packing, velocity slice);
# app renderPictures. Debian's VTK renders through X11 only and aborts without a display, so the
# reports never link this library: they run renderPictures (core's runRenderer, under xvfb-run).
add_library(packfoam_render src/Scene.cpp src/PackingPicture.cpp src/VelocityPicture.cpp)
add_library(packfoam::render ALIAS packfoam_render)
target_include_directories(packfoam_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(packfoam_render_vtk VTK::CommonCore VTK::CommonDataModel VTK::CommonColor VTK::FiltersSources VTK::IOImage
  VTK::IOXML VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::RenderingAnnotation)
target_link_libraries(packfoam_render PUBLIC packfoam::core PRIVATE ${packfoam_render_vtk} packfoam_warnings)
# The object factories (vtkRenderWindow -> the X11 OpenGL window, the FreeType text).
vtk_module_autoinit(TARGETS packfoam_render MODULES ${packfoam_render_vtk})

add_executable(renderPictures apps/renderPictures.cpp)
target_link_libraries(renderPictures PRIVATE packfoam::render packfoam_warnings)
