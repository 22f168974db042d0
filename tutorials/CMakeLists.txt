# Every tutorial's short mode (Allrun -test) is a CTest case with the label "tutorial".
file(GLOB_RECURSE tutorial_allruns CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/Allrun)
foreach(allrun ${tutorial_allruns})
  get_filename_component(dir ${allrun} DIRECTORY)
  file(RELATIVE_PATH name ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  add_test(NAME tutorial/${name} COMMAND ${allrun} -test)
  set_tests_properties(tutorial/${name} PROPERTIES LABELS tutorial
    ENVIRONMENT "PACKFOAM_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" TIMEOUT 900)
endforeach()
