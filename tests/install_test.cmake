# cmake --install of BUILD into WORK/prefix, then the project CONSUMER configured and built against
# that prefix alone (find_package(armature)) and run; fails unless it prints EXPECTED. The
# installed tool must report the version, and with PYTHON, the installed Python package (under
# PYTHON_DIR of the prefix) must import and extract. SANITIZE: the libraries were built with the
# sanitizers, so the consumer is built with them too.
file(REMOVE_RECURSE "${WORK}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${command} failed (${status}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${WORK}/prefix")
set(flags "")
if(SANITIZE)
  # Compiled with the sanitizers too: Eigen allocates differently under AddressSanitizer, and an
  # inline destructor of the consumer's must free what the library's code allocated.
  set(flags "-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
run("${CMAKE_COMMAND}" -S "${CONSUMER}" -B "${WORK}/build" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${WORK}/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${flags})
run("${CMAKE_COMMAND}" --build "${WORK}/build")
run("${WORK}/build/consumer")
if(NOT out STREQUAL EXPECTED)
  message(FATAL_ERROR "the consumer printed\n${out}\nexpected\n${EXPECTED}")
endif()
message(STATUS "the consumer built against ${WORK}/prefix and printed:\n${out}")
run("${WORK}/prefix/bin/armature" --version)
if(NOT out STREQUAL "armature ${VERSION}\n")
  message(FATAL_ERROR "the installed tool's --version printed '${out}', expected 'armature ${VERSION}'")
endif()
if(PYTHON)
  run("${CMAKE_COMMAND}" -E env "PYTHONPATH=${WORK}/prefix/${PYTHON_DIR}" "${PYTHON}" -c
      "import armature\nt, v, i, truth = armature.synth(scene='chain', frames=60, seed=1)\nm = armature.extract(t, v, i)\nprint(armature.__file__, len(m['parts']), 'parts')")
  if(NOT out MATCHES "^${WORK}/prefix/${PYTHON_DIR}/armature/__init__.py 3 parts\n$")
    message(FATAL_ERROR "the installed Python package printed '${out}'")
  endif()
endif()
