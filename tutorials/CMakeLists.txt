# Every tutorial's short mode (Allrun -test) is a CTest case with the label "tutorial".
# It runs in a copy under build/tutorials, so the source tree stays clean.
file(GLOB_RECURSE tutorial_allruns CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/Allrun)
foreach(allrun ${tutorial_allruns})
  get_filename_component(dir ${allrun} DIRECTORY)
  file(RELATIVE_PATH name ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  set(copy ${CMAKE_BINARY_DIR}/tutorials)
  add_test(NAME tutorial/${name}
    COMMAND bash -c "rm -rf '${copy}/${name}' && mkdir -p '${copy}/${name}' && cp '${CMAKE_CURRENT_SOURCE_DIR}/RunFunctions' '${copy}/' && cp -r '${dir}/.' '${copy}/${name}/' && '${copy}/${name}/Allrun' -test")
  set_tests_properties(tutorial/${name} PROPERTIES LABELS tutorial
    ENVIRONMENT "PACKFOAM_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" TIMEOUT 900)
endforeach()

# An Allrun's own flags: gridConvergence -fine adds the next resolution (64^3 in short mode) and
# the report extrapolates from the three finest; and the arguments parseRunArgs accepts.
set(copy ${CMAKE_BINARY_DIR}/tutorials/fine)
add_test(NAME tutorial/paper/gridConvergence/fine
  COMMAND bash -c "rm -rf '${copy}' && mkdir -p '${copy}/paper/gridConvergence' && cp '${CMAKE_CURRENT_SOURCE_DIR}/RunFunctions' '${copy}/' && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/paper/gridConvergence/.' '${copy}/paper/gridConvergence/' && cd '${copy}/paper/gridConvergence' && ./Allrun -test -fine && grep -q '^| case-64 | lbm' postProcessing/permeabilityReport/report.md && grep -q '| lbm BGK | 64, 32, 24 |' postProcessing/permeabilityReport/report.md")
set_tests_properties(tutorial/paper/gridConvergence/fine PROPERTIES LABELS tutorial
  ENVIRONMENT "PACKFOAM_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" TIMEOUT 900)
add_test(NAME tutorial/RunFunctions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testRunFunctions.sh)
set_tests_properties(tutorial/RunFunctions PROPERTIES LABELS tutorial)
