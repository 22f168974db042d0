# Every tutorial's short mode (Allrun -test) is a CTest case with the label "tutorial".
# It runs in a copy under build/tutorials (its own folder per test), so the source tree stays clean.

# packfoam_tutorial_test(<test name> <tutorial folder> <copy folder> <Allrun arguments> [check]):
# copies the tutorial and RunFunctions, runs its Allrun with the arguments, then the check
# (a shell command run in the copy) if given.
function(packfoam_tutorial_test test name copy args)
  set(check "")
  if(ARGC GREATER 4)
    set(check " && cd '${copy}/${name}' && ${ARGV4}")
  endif()
  add_test(NAME ${test}
    COMMAND bash -c "rm -rf '${copy}/${name}' && mkdir -p '${copy}/${name}' && cp '${CMAKE_CURRENT_SOURCE_DIR}/RunFunctions' '${copy}/' && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/${name}/.' '${copy}/${name}/' && '${copy}/${name}/Allrun' ${args}${check}")
  set_tests_properties(${test} PROPERTIES LABELS tutorial
    ENVIRONMENT "PACKFOAM_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" TIMEOUT 900)
endfunction()

file(GLOB_RECURSE tutorial_allruns CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/Allrun)
foreach(allrun ${tutorial_allruns})
  get_filename_component(dir ${allrun} DIRECTORY)
  file(RELATIVE_PATH name ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  packfoam_tutorial_test(tutorial/${name} ${name} ${CMAKE_BINARY_DIR}/tutorials -test)
endforeach()

# An Allrun's own flags: gridConvergence -fine adds the next resolution (64^3 in short mode) and
# the report extrapolates from the three finest; and the arguments parseRunArgs accepts.
packfoam_tutorial_test(tutorial/paper/gridConvergence/fine paper/gridConvergence ${CMAKE_BINARY_DIR}/tutorials/fine
  "-test -fine"
  "grep -q '^| case-64 | lbm' postProcessing/permeabilityReport/report.md && grep -q '| lbm BGK | 64, 32, 24 |' postProcessing/permeabilityReport/report.md")
add_test(NAME tutorial/RunFunctions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testRunFunctions.sh)
set_tests_properties(tutorial/RunFunctions PROPERTIES LABELS tutorial)
