# armature::eval — the evaluation library: scoring, sweeps (plan, execution, CSV files), the gate,
# datasets. The `armature` command line tool is in cli/.
add_library(armature_eval
  src/oracle.cc
  src/peers.cc
  src/score.cc
  src/sweep.cc
  src/sweep_files.cc
  src/gate.cc
  src/hopkins.cc
  src/process.cc
)
add_library(armature::eval ALIAS armature_eval)
set_target_properties(armature_eval PROPERTIES EXPORT_NAME eval)
target_include_directories(armature_eval PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(armature_eval PUBLIC armature::core armature::synth PRIVATE armature::track opencv_core)
target_compile_options(armature_eval PRIVATE ${ARMATURE_WARNINGS})

install(TARGETS armature_eval EXPORT armatureTargets)
install(DIRECTORY include/ TYPE INCLUDE)

add_subdirectory(cli)

# Python bindings; not in sanitizer or fuzz builds, whose libraries a plain Python cannot load.
option(ARMATURE_PYTHON "Build the Python package (pybind11)" ON)
if(ARMATURE_PYTHON AND NOT ARMATURE_SANITIZE AND NOT ARMATURE_FUZZ)
  add_subdirectory(python)
  set(ARMATURE_PYTHON_BUILT ON PARENT_SCOPE)
  set(ARMATURE_PYTHON_INSTALL_DIR "${ARMATURE_PYTHON_INSTALL_DIR}" PARENT_SCOPE)
  set(Python_EXECUTABLE "${Python_EXECUTABLE}" PARENT_SCOPE)
endif()
