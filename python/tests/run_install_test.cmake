# python_install (python/tests/CMakeLists.txt): installs the python component into PREFIX, then
# checks that `import vpc` from PREFIX/PACKAGE_DIR gives the installed module, and that the
# system Python's path holds INSTALL_PREFIX/PACKAGE_DIR, the build's own prefix, when that is
# /usr/local or /usr.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --component python
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "python_install: cmake --install failed (${rc})")
endif()
# With the prefix /usr/local (the default) or /usr, the system Python finds the package without
# PYTHONPATH: its path holds <prefix>/PACKAGE_DIR.
set(check "import sys, vpc; \
assert vpc.__file__.startswith('${PREFIX}/${PACKAGE_DIR}/vpc/'), vpc.__file__; \
assert '${INSTALL_PREFIX}' not in ('/usr/local', '/usr') or '${INSTALL_PREFIX}/${PACKAGE_DIR}' in sys.path, sys.path; \
vpc.VpcOptions(horizon=3)")
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${PACKAGE_DIR} ${PYTHON} -c "${check}"
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "python_install: the installed package does not import (${rc})")
endif()
