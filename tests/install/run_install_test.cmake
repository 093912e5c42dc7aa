# Installs the build tree into a fresh prefix, then configures, builds and runs the consumer
# project of this folder against it with find_package(vpc CONFIG REQUIRED), and runs the
# embedding example on the section 5.2-5.5 setups, reproducibly. CXX_FLAGS: the
# consumer's own compile flags (tests/CMakeLists.txt passes the project's warnings).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: command failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" -DVPC_SOURCE_DIR=${SOURCE_DIR})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 2)
run(${WORK_DIR}/build/vpc_consumer)
# The embedding example with the library's defaults, its deadline out of reach (--reproducible:
# the step budget alone ends every step, so the verdict is the same under any load): it exits 0
# only if the loop converged with every constraint held (its own checks of the true distances
# and joint limits).
foreach(section 5.2 5.3 5.4 5.5)
  run(${WORK_DIR}/build/vpc_embed ${section} --reproducible)
endforeach()
