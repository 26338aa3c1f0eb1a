# armature::synth — Box2D scenes, feature sampling, noise models and ground truth.
add_library(armature_synth
  src/analytic.cc
  src/features.cc
  src/generate.cc
  src/random.cc
  src/render.cc
  src/scene.cc
  src/simulate.cc
  src/truth.cc
)
add_library(armature::synth ALIAS armature_synth)
set_target_properties(armature_synth PROPERTIES EXPORT_NAME synth)
target_include_directories(armature_synth PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(armature_synth PUBLIC armature::core opencv_core PRIVATE box2d::box2d opencv_imgproc
  opencv_imgcodecs opencv_videoio)
target_compile_options(armature_synth PRIVATE ${ARMATURE_WARNINGS})

install(TARGETS armature_synth EXPORT armatureTargets)
install(DIRECTORY include/ TYPE INCLUDE)
