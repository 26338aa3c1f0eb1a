# A project of someone else's that uses the installed package (tests/install_test.cmake builds it).
cmake_minimum_required(VERSION 3.18)
project(consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(armature 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE armature::core armature::synth)
