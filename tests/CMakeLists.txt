# GoogleTest: one <unit>_test.cc per unit, registered by armature_add_test().
include(GoogleTest)

# Helpers shared by the tests: running the tool, and the plain reference versions of the kernels.
# The scenes with analytic ground truth are synth's (armature/synth/analytic.h).
add_library(armature_test_support STATIC support/cli_run.cc support/reference.cc)
target_include_directories(armature_test_support PUBLIC support)
target_compile_definitions(armature_test_support PRIVATE ARMATURE_CLI="$<TARGET_FILE:armature>")
target_link_libraries(armature_test_support PUBLIC armature::core armature::synth armature::eval)
target_compile_options(armature_test_support PRIVATE ${ARMATURE_WARNINGS})

function(armature_add_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE armature_test_support GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE ${ARMATURE_WARNINGS})
  target_compile_definitions(${name} PRIVATE ARMATURE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

armature_add_test(triangulate_test)
armature_add_test(filter_test)
armature_add_test(orientation_test)
armature_add_test(pyramid_test)
armature_add_test(parts_test)
armature_add_test(motion_test)
armature_add_test(ssc_test)
armature_add_test(ransac_test)
armature_add_test(hypotheses_test)
armature_add_test(verify_test armature::synth)
armature_add_test(baseline_joints_test)
armature_add_test(tree_test)
armature_add_test(extract_test armature::eval)
armature_add_test(io_test)
armature_add_test(settings_test armature::eval armature_cli)
armature_add_test(cli_test armature::eval)
target_compile_definitions(cli_test PRIVATE ARMATURE_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test armature)
armature_add_test(golden_test)
armature_add_test(synth_test armature::synth)
armature_add_test(score_test armature::eval)
armature_add_test(oracle_test armature::eval)
armature_add_test(sweep_test armature::eval)
armature_add_test(gate_test armature::eval)
add_dependencies(sweep_test armature)
add_dependencies(gate_test armature)
armature_add_test(hopkins_test armature::eval)
armature_add_test(track_test armature::track armature::eval opencv_imgproc opencv_imgcodecs)

# The same extraction from every build of the library: SIMD clones picked at load time (the
# library everyone links), baseline x86-64 only, and AVX2 only. Their outputs must be identical
# bit for bit (src/simd.h says why they are); compare_outputs.cmake runs the probes and compares.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # Every translation unit of a probe is built with its library's instruction set: Eigen's
  # alignment differs with AVX, and must agree across a program.
  set(isa_armature_core "")
  set(isa_armature_core_x86_64 -DARMATURE_NO_CLONES)
  set(isa_armature_core_avx2 -DARMATURE_NO_CLONES -mavx2)
  armature_core_library(armature_core_x86_64 ${isa_armature_core_x86_64})
  armature_core_library(armature_core_avx2 ${isa_armature_core_avx2})
  set(probes)
  foreach(core armature_core armature_core_x86_64 armature_core_avx2)
    # The analytic scene's sources are built into each probe, with its instruction set.
    add_executable(isa_probe_${core} isa_probe.cc ${PROJECT_SOURCE_DIR}/synth/src/analytic.cc
                   ${PROJECT_SOURCE_DIR}/synth/src/random.cc)
    target_include_directories(isa_probe_${core} PRIVATE ${PROJECT_SOURCE_DIR}/synth/include)
    target_link_libraries(isa_probe_${core} PRIVATE ${core})
    target_compile_options(isa_probe_${core} PRIVATE ${ARMATURE_WARNINGS} ${isa_${core}})
    list(APPEND probes $<TARGET_FILE:isa_probe_${core}>)
  endforeach()
  add_test(NAME Isa.EveryBuildOfTheLibraryGivesTheSameBits
           COMMAND ${CMAKE_COMMAND} "-DPROBES=${probes}"
                   -DINPUT=${PROJECT_SOURCE_DIR}/tests/data/three_link_chain.csv
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/isa_probe
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_outputs.cmake)
endif()

# The installed package, as another project uses it: its headers, libraries and
# armatureConfig.cmake alone (tests/data/consumer, built against the install prefix).
add_test(NAME Install.AProjectBuildsAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/data/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test -DGENERATOR=${CMAKE_GENERATOR}
                 -DVERSION=${PROJECT_VERSION} -DSANITIZE=${ARMATURE_SANITIZE}
                 -DPYTHON=$<$<BOOL:${ARMATURE_PYTHON_BUILT}>:${Python_EXECUTABLE}>
                 -DPYTHON_DIR=${ARMATURE_PYTHON_INSTALL_DIR}
                 "-DEXPECTED=3 parts, 2 joints\njoint 0-1 within 1e-6 px: yes\njoint 1-2 within 1e-6 px: yes\n"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)

# The Python package against the tool: the same models, scores and files (tests/python).
if(ARMATURE_PYTHON_BUILT)
  add_test(NAME Python.TheBindingsGiveTheToolsModelsScoresAndFiles
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_armature.py -v)
  set_tests_properties(Python.TheBindingsGiveTheToolsModelsScoresAndFiles PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ARMATURE_CLI=$<TARGET_FILE:armature>")
endif()

add_subdirectory(fuzz)
