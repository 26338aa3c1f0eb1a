# The Python package `armature` (pybind11): build/python/armature is importable from the build
# tree (PYTHONPATH=build/python); cmake --install puts it in the site-packages of the Python it
# was built for, under the install prefix. Debian's Python (/usr/bin/python3) is the default,
# since its numpy is a Debian package.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(ARMATURE_PYTHON_OUT ${PROJECT_BINARY_DIR}/python/armature)
pybind11_add_module(armature_python bindings.cc)
set_target_properties(armature_python PROPERTIES OUTPUT_NAME _armature LIBRARY_OUTPUT_DIRECTORY ${ARMATURE_PYTHON_OUT})
target_link_libraries(armature_python PRIVATE armature::core armature::synth armature::eval)
target_compile_options(armature_python PRIVATE ${ARMATURE_WARNINGS})
configure_file(armature/__init__.py ${ARMATURE_PYTHON_OUT}/__init__.py COPYONLY)
# The static libraries it links go into a shared object.
set_target_properties(armature_core armature_synth armature_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Site-packages relative to the prefix it was found under (/usr/lib/python3/dist-packages:
# lib/python3/dist-packages), so that --prefix P installs into P.
string(REGEX REPLACE "^/usr/(local/)?" "" site "${Python_SITEARCH}")
set(ARMATURE_PYTHON_INSTALL_DIR "${site}" CACHE PATH "Where the Python package is installed, relative to the prefix")
install(TARGETS armature_python LIBRARY DESTINATION ${ARMATURE_PYTHON_INSTALL_DIR}/armature)
install(FILES armature/__init__.py DESTINATION ${ARMATURE_PYTHON_INSTALL_DIR}/armature)
set(ARMATURE_PYTHON_INSTALL_DIR "${ARMATURE_PYTHON_INSTALL_DIR}" PARENT_SCOPE)
set(Python_EXECUTABLE "${Python_EXECUTABLE}" PARENT_SCOPE)
