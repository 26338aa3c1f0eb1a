# armature::core — the extraction library: one header per stage, extract() composing them.
add_library(armature_core
  src/extract.cc
  src/filter.cc
  src/hypotheses.cc
  src/io.cc
  src/orientation.cc
  src/parts.cc
  src/pyramid.cc
  src/simd.cc
  src/tree.cc
  src/triangulate.cc
  src/types.cc
  src/verify.cc
)
add_library(armature::core ALIAS armature_core)
target_include_directories(armature_core PUBLIC include PRIVATE src)
target_link_libraries(armature_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE opencv_core opencv_imgproc OpenMP::OpenMP_CXX)
# No fused multiply-add: the SIMD clones (src/simd.h) must round alike on every CPU. No errno
# from math functions and no floating-point traps (nothing reads either), so that std::sqrt and
# the selects of branch-free code vectorise on AVX2 as on AVX-512; values do not change. The
# inlined SIMD helpers pass 64-byte vectors, which -Wpsabi would flag in the baseline clone.
target_compile_options(armature_core PRIVATE ${ARMATURE_WARNINGS} -ffp-contract=off -fno-math-errno
  -fno-trapping-math -Wno-psabi)
