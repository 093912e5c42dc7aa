// The Python module `vpc._vpc`, re-exported by the package `vpc` (python/vpc/__init__.py): the
// library's C++ API through pybind11, one binding file per part (python/src/bind_*.cpp).
#include "bindings.hpp"

PYBIND11_MODULE(_vpc, m) {
  m.doc() =
      "Visual Predictive Control of several robot arms sharing one workspace (the C++ library vpc "
      "through pybind11).";
  m.attr("__version__") = VPC_VERSION;
  vpc::python::bind_errors(m);
  vpc::python::bind_models(m);
  vpc::python::bind_options(m);
  vpc::python::bind_controller(m);
  vpc::python::bind_simulation(m);
}
