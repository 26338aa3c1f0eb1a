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
target_include_directories(armature_synth PUBLIC include)
target_link_libraries(armature_synth PUBLIC armature::core opencv_core PRIVATE box2d::box2d opencv_imgproc
  opencv_imgcodecs opencv_videoio)
target_compile_options(armature_synth PRIVATE ${ARMATURE_WARNINGS})
