# Google Benchmark programs, registered by armature_add_benchmark().
find_package(benchmark REQUIRED)

add_library(armature_bench_data STATIC bench_data.cc)
target_link_libraries(armature_bench_data PUBLIC armature::core armature::synth)
target_compile_options(armature_bench_data PRIVATE ${ARMATURE_WARNINGS})

function(armature_add_benchmark name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE armature_bench_data benchmark::benchmark ${ARGN})
  target_compile_options(${name} PRIVATE ${ARMATURE_WARNINGS})
endfunction()

armature_add_benchmark(stages_benchmark OpenMP::OpenMP_CXX)
armature_add_benchmark(io_benchmark)
target_compile_definitions(io_benchmark PRIVATE ARMATURE_CLI="$<TARGET_FILE:armature>")
add_dependencies(io_benchmark armature)

# CI keeps the benchmarks working: each runs once, as a test, with a tiny minimum time. Their
# inputs (io_benchmark's CSVs, 560 MB) are cached in the temporary directory, which for the
# tests is one in the build tree, so that a test run leaves nothing behind outside it.
set(ARMATURE_BENCH_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${ARMATURE_BENCH_TMP})
foreach(b stages_benchmark io_benchmark)
  add_test(NAME ${b}_smoke COMMAND ${b} --benchmark_min_time=0.0001 --benchmark_format=console)
  set_tests_properties(${b}_smoke PROPERTIES TIMEOUT 900 LABELS benchmark ENVIRONMENT "TMPDIR=${ARMATURE_BENCH_TMP}")
endforeach()
