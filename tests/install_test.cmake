# cmake --install of BUILD into WORK/prefix, then the project CONSUMER configured and built against
# that prefix alone (find_package(armature)) and run; fails unless it prints EXPECTED. The
# installed tool must report the version. SANITIZE: the libraries were built with the
# sanitizers, so the consumer links their runtimes.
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
  set(flags "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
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
