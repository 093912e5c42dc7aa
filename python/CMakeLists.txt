# The Python module `vpc` (pybind11): the package python/vpc around the compiled module
# vpc._vpc, which links the library compiled once (vpc::compiled) and the scenario runner
# (vpc_app, for vpc.run_scenario). Built when pybind11 and the Python headers are found
# (Debian: pybind11-dev, python3-dev, python3-numpy; scripts/setup.sh installs them).
#
# In the build tree the package is <build>/python/vpc (PYTHONPATH=<build>/python); `cmake --install`
# puts it into VPC_PYTHON_INSTALL_DIR under the prefix, a folder on the system Python's path.

if(NOT TARGET vpc_app)
  message(STATUS "vpc: Python module not built: it needs the apps (VPC_BUILD_APPS=ON)")
  return()
endif()

# PYBIND11_FINDPYTHON: pybind11 takes the Python that FindPython3 found (Python3_EXECUTABLE, the
# root CMakeLists.txt's choice), not an older lookup of its own.
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
  if(VPC_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "VPC_BUILD_PYTHON=ON: pybind11 (${pybind11_FOUND}) or the Python "
                        "headers (${Python3_Development.Module_FOUND}) not found; install "
                        "pybind11-dev python3-dev (scripts/setup.sh)")
  endif()
  message(STATUS "vpc: Python module not built: pybind11-dev or python3-dev not found")
  return()
endif()

# The system Python's folder for packages under the prefix: Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages (/usr/local/... with the default prefix), others
# site-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sysconfig; print('dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages')"
  OUTPUT_VARIABLE _vpc_packages_folder OUTPUT_STRIP_TRAILING_WHITESPACE)
set(VPC_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_vpc_packages_folder}"
    CACHE STRING "Where `cmake --install` puts the Python package vpc, under the prefix")

set(VPC_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR})
# The module is a shared object: the static libraries it links must be position independent.
set_target_properties(vpc_compiled vpc_app_common vpc_app_scenario vpc_app_campaign
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no -flto (a link-time pass over the bindings for nothing measurable: the step runs
# in vpc_compiled) and no strip, as the project's other targets.
pybind11_add_module(vpc_python MODULE NO_EXTRAS src/module.cpp src/bind_models.cpp src/bind_options.cpp
                    src/bind_controller.cpp src/bind_simulation.cpp)
set_target_properties(vpc_python PROPERTIES OUTPUT_NAME _vpc LIBRARY_OUTPUT_DIRECTORY
                                                             ${VPC_PYTHON_BUILD_DIR}/vpc)
target_link_libraries(vpc_python PRIVATE vpc_app vpc_warnings)
target_compile_definitions(vpc_python PRIVATE VPC_VERSION="${PROJECT_VERSION}")
configure_file(vpc/__init__.py ${VPC_PYTHON_BUILD_DIR}/vpc/__init__.py COPYONLY)

install(TARGETS vpc_python LIBRARY DESTINATION ${VPC_PYTHON_INSTALL_DIR}/vpc COMPONENT python)
install(FILES ${VPC_PYTHON_BUILD_DIR}/vpc/__init__.py DESTINATION ${VPC_PYTHON_INSTALL_DIR}/vpc
        COMPONENT python)

if(VPC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
