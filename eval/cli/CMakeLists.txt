# `armature`: the command line tool — one file per command, the overlay drawing, and the flags
# made from the settings tables (a library of its own, which the tests also link). Built as
# build/eval/armature.
add_library(armature_cli STATIC settings_flags.cc)
target_include_directories(armature_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(armature_cli PUBLIC armature::core CLI11::CLI11)
target_compile_options(armature_cli PRIVATE ${ARMATURE_WARNINGS})

add_executable(armature main.cc extract_command.cc synth_command.cc overlay_command.cc overlay.cc
  score_command.cc sweep_command.cc gate_command.cc hopkins_command.cc track_command.cc convert_command.cc)
set_target_properties(armature PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/eval)
# The sweep report script: beside the installed tool in share/armature, else in the sources.
target_compile_definitions(armature PRIVATE ARMATURE_SWEEP_REPORT="${CMAKE_CURRENT_SOURCE_DIR}/sweep_report.py"
  ARMATURE_INSTALLED_REPORT="${CMAKE_INSTALL_DATADIR}/armature/sweep_report.py"
  ARMATURE_VERSION="${PROJECT_VERSION}")
target_link_libraries(armature PRIVATE armature_cli armature::eval armature::track armature::synth opencv_core opencv_imgproc
  opencv_imgcodecs)
target_compile_options(armature PRIVATE ${ARMATURE_WARNINGS})
install(TARGETS armature)
install(FILES sweep_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/armature)
