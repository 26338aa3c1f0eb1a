# armature::core — the extraction library: one header per stage, extract() composing them.
set(ARMATURE_CORE_SOURCES
  src/baseline_joints.cc
  src/extract.cc
  src/filter.cc
  src/hypotheses.cc
  src/hopkins_mat.cc
  src/json.cc
  src/model_json.cc
  src/ordered_residuals.cc
  src/orientation.cc
  src/motion.cc
  src/motion_split.cc
  src/motion_subspace.cc
  src/parts.cc
  src/pyramid.cc
  src/ransac.cc
  src/spectral.cc
  src/ssc.cc
  src/settings.cc
  src/kernels/joint_selection.cc
  src/kernels/simd.cc
  src/kernels/triangle_signals.cc
  src/kernels/turns.cc
  src/tree.cc
  src/trajectories_io.cc
  src/triangulate.cc
  src/types.cc
  src/verify.cc
)
list(TRANSFORM ARMATURE_CORE_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set(ARMATURE_CORE_SOURCES "${ARMATURE_CORE_SOURCES}" PARENT_SCOPE)  # for the tests' builds

# The library from these sources with extra compile options; the tests also build it for one
# instruction set at a time (ARMATURE_NO_CLONES) to check that every build gives the same bits.
function(armature_core_library name)
  add_library(${name} ${ARMATURE_CORE_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_FUNCTION_LIST_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                             PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/src)
  target_link_libraries(${name}
    PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
    PRIVATE opencv_core opencv_imgproc OpenMP::OpenMP_CXX PkgConfig::MATIO ZLIB::ZLIB)
  # No fused multiply-add: the SIMD clones (src/kernels/simd.h) must round alike on every CPU. No errno
  # from math functions and no floating-point traps (nothing reads either), so that std::sqrt and
  # the selects of branch-free code vectorise on AVX2 as on AVX-512; values do not change. The
  # inlined SIMD helpers pass 64-byte vectors, which -Wpsabi would flag in the baseline clone.
  target_compile_options(${name} PRIVATE ${ARMATURE_WARNINGS} -ffp-contract=off -fno-math-errno
    -fno-trapping-math -Wno-psabi ${ARGN})
endfunction()

armature_core_library(armature_core)
add_library(armature::core ALIAS armature_core)
set_target_properties(armature_core PROPERTIES EXPORT_NAME core)

# armature::track — KLT tracks from a video or a folder of frames (track.h): the input side of the
# method, apart from the core so that the core needs no video I/O.
add_library(armature_track src/track.cc)
add_library(armature::track ALIAS armature_track)
set_target_properties(armature_track PROPERTIES EXPORT_NAME track)
target_include_directories(armature_track PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(armature_track PUBLIC armature::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_video opencv_videoio)
target_compile_options(armature_track PRIVATE ${ARMATURE_WARNINGS})

install(TARGETS armature_core armature_track EXPORT armatureTargets)
install(DIRECTORY include/ TYPE INCLUDE)
