# GoogleTest: one <unit>_test.cc per unit, registered by armature_add_test().
include(GoogleTest)

# Helpers shared by the tests: scenes with analytic ground truth.
add_library(armature_test_support STATIC support/hinged_scene.cc)
target_include_directories(armature_test_support PUBLIC support)
target_link_libraries(armature_test_support PUBLIC armature::core)
target_compile_options(armature_test_support PRIVATE ${ARMATURE_WARNINGS})

function(armature_add_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE armature_test_support GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_options(${name} PRIVATE ${ARMATURE_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    ARMATURE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ARMATURE_CLI="$<TARGET_FILE:armature>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

armature_add_test(triangulate_test)
armature_add_test(filter_test)
armature_add_test(orientation_test)
armature_add_test(pyramid_test)
armature_add_test(parts_test)
armature_add_test(hypotheses_test)
armature_add_test(verify_test)
armature_add_test(tree_test)
armature_add_test(extract_test)
armature_add_test(io_test)
armature_add_test(cli_test)
add_dependencies(cli_test armature)
armature_add_test(golden_test)
armature_add_test(synth_test armature::synth)
armature_add_test(score_test armature::eval)
armature_add_test(sweep_test armature::eval)
armature_add_test(gate_test armature::eval)
add_dependencies(sweep_test armature)
add_dependencies(gate_test armature)
armature_add_test(hopkins_test armature::eval)
