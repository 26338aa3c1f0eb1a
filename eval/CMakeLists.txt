# The `armature` command line tool.
add_executable(armature main.cc extract_command.cc)
target_link_libraries(armature PRIVATE armature::core CLI11::CLI11)
target_compile_options(armature PRIVATE ${ARMATURE_WARNINGS})
