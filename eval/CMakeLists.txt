# The `armature` command line tool.
add_executable(armature main.cc extract_command.cc synth_command.cc overlay_command.cc overlay.cc)
target_link_libraries(armature PRIVATE armature::core armature::synth CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_options(armature PRIVATE ${ARMATURE_WARNINGS})
