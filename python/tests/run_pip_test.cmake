# python_pip_wheel (python/tests/CMakeLists.txt): copies what `pip install .` reads (setup.py,
# pyproject.toml, setup.cfg, README.md, LICENSE, CMakeLists.txt, python/vpc) into WORK_DIR, builds
# a wheel there with the system's setuptools, offline, from the configured BUILD_DIR, installs it
# into WORK_DIR/site and imports it from there.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/src/python ${WORK_DIR}/wheel)
foreach(f setup.py pyproject.toml setup.cfg README.md LICENSE CMakeLists.txt)
  file(COPY ${SOURCE_DIR}/${f} DESTINATION ${WORK_DIR}/src)
endforeach()
file(COPY ${SOURCE_DIR}/python/vpc DESTINATION ${WORK_DIR}/src/python)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "python_pip_wheel: command failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} -E env VPC_BUILD_DIR=${BUILD_DIR} PIP_NO_INDEX=1 ${PYTHON} -m pip wheel
    --no-build-isolation --no-deps -w ${WORK_DIR}/wheel ${WORK_DIR}/src)
file(GLOB wheels ${WORK_DIR}/wheel/vpc-*.whl)
list(LENGTH wheels n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "python_pip_wheel: expected one wheel in ${WORK_DIR}/wheel, found '${wheels}'")
endif()
run(${PYTHON} -m pip install --no-index --no-deps --target ${WORK_DIR}/site ${wheels})
run(${CMAKE_COMMAND} -E env PYTHONPATH=${WORK_DIR}/site ${PYTHON} -c
    "import vpc; assert vpc.__file__.startswith('${WORK_DIR}/site/vpc/'), vpc.__file__; print(vpc.__version__, vpc.VpcOptions())")
