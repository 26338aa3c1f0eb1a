cmake_minimum_required(VERSION 3.18)
project(armature VERSION 0.1.0 DESCRIPTION "Articulated models from 2D trajectories" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every dependency is a Debian 12 package (run.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(box2d 2.4 REQUIRED)
find_package(ZLIB REQUIRED)  # the Hopkins reader inflates .mat headers to check them (matio uses it too)
# matio ships no CMake package, only a pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

# ./run.sh test --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer on everything built
# here; any report fails the test that made it.
option(ARMATURE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ARMATURE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# ./run.sh fuzz: everything instrumented for libFuzzer (clang only), with the same sanitizers, and
# one instruction set (the SIMD clones' load-time dispatch adds nothing to fuzz).
option(ARMATURE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(ARMATURE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARMATURE_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_compile_definitions(ARMATURE_NO_CLONES)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only.
set(ARMATURE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

include(CTest)

add_subdirectory(lib)
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(bench)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
elseif(ARMATURE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
