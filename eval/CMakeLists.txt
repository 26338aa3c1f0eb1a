# armature::eval — scoring, sweeps, the gate, Hopkins 155; and the `armature` command line tool.
add_library(armature_eval
  src/score.cc
  src/sweep.cc
  src/gate.cc
  src/hopkins.cc
)
add_library(armature::eval ALIAS armature_eval)
target_include_directories(armature_eval PUBLIC include)
target_link_libraries(armature_eval PUBLIC armature::core armature::synth PRIVATE dlib::dlib PkgConfig::MATIO)
target_compile_options(armature_eval PRIVATE ${ARMATURE_WARNINGS})

add_executable(armature main.cc extract_command.cc synth_command.cc overlay_command.cc overlay.cc
  score_command.cc sweep_command.cc gate_command.cc hopkins_command.cc)
target_compile_definitions(armature PRIVATE ARMATURE_SWEEP_REPORT="${CMAKE_CURRENT_SOURCE_DIR}/sweep_report.py")
target_link_libraries(armature PRIVATE armature::eval CLI11::CLI11 opencv_core opencv_imgproc
  opencv_imgcodecs)
target_compile_options(armature PRIVATE ${ARMATURE_WARNINGS})
