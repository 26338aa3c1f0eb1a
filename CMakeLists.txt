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
# here; any report fails the test that made it. A report needs line tables only (-g1, after the
# build type's -g, wins); full debug information makes the sanitized tree three times larger,
# enough to fill a CI machine's disk.
option(ARMATURE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(ARMATURE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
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
include(GNUInstallDirs)

add_subdirectory(lib)
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(bench)

# cmake --install: the libraries, their headers, the tool and a CMake package, so that a
# project finds them with find_package(armature) and links armature::core, ::track, ::synth and
# ::eval (lib/armatureConfig.cmake.in finds their dependencies).
include(CMakePackageConfigHelpers)
set(ARMATURE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/armature)
install(EXPORT armatureTargets NAMESPACE armature:: DESTINATION ${ARMATURE_CMAKE_DIR})
configure_package_config_file(lib/armatureConfig.cmake.in ${PROJECT_BINARY_DIR}/armatureConfig.cmake
                              INSTALL_DESTINATION ${ARMATURE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/armatureConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/armatureConfig.cmake ${PROJECT_BINARY_DIR}/armatureConfigVersion.cmake
        DESTINATION ${ARMATURE_CMAKE_DIR})

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
elseif(ARMATURE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
