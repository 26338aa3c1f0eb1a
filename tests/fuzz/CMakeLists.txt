# The fuzz targets (fuzz.h), one per reader and one for extract(). Every ordinary build links each
# with replay_main.cc and ctest replays its committed corpus (corpus/<target>/, crashes found
# included), so the corpus is a regression suite. With ARMATURE_FUZZ (clang; ./run.sh fuzz) they
# are libFuzzer programs instead.
#
# The seeds: files the tool writes (`armature synth` of chain, human and two-objects at 3–20
# frames, their `extract` models; score's are truth, a NUL byte, model), results/'s sweep configs
# and gate baseline, hand-written CSVs, make_mat_seeds.py's .mat files, and for extract a hinge of
# 12 points over 12 frames encoded as extract_fuzz.cc reads bytes, for each of its methods.
set(ARMATURE_FUZZ_TARGETS csv model truth sweep_config gate_baseline hopkins extract score)
add_custom_target(fuzz_targets)
foreach(t ${ARMATURE_FUZZ_TARGETS})
  if(ARMATURE_FUZZ)
    add_executable(${t}_fuzz ${t}_fuzz.cc)
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${t}_fuzz ${t}_fuzz.cc replay_main.cc)
    add_test(NAME Fuzz.${t}.ReplaysItsCorpus COMMAND ${t}_fuzz ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
  target_link_libraries(${t}_fuzz PRIVATE armature::core armature::synth armature::eval)
  target_compile_options(${t}_fuzz PRIVATE ${ARMATURE_WARNINGS})
  add_dependencies(fuzz_targets ${t}_fuzz)
endforeach()
