// What the binding files of the Python module `vpc` share (python/src/*.cpp): pybind11, the
// library's declarations, and the helpers that make the C++ structs Pythonic.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

namespace vpc::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_models(py::module_& m);
void bind_options(py::module_& m);
void bind_controller(py::module_& m);
void bind_simulation(py::module_& m);

/// A pose from a 4x4 homogeneous matrix. @throws vpc::InvalidArgument naming `what` for a last
/// row other than (0, 0, 0, 1) or a value that is not finite (the rotation is checked where the
/// pose is used).
Pose to_pose(const Eigen::Matrix4d& T, const char* what);
/// The 4x4 homogeneous matrix of a pose.
inline Eigen::Matrix4d to_matrix(const Pose& T) { return T.matrix(); }

/// A (rows x 3) array of points as Vec3s. @throws vpc::InvalidArgument naming `what` for an
/// array of another width.
std::vector<Vec3> to_points(const Eigen::Ref<const Eigen::MatrixXd>& points, const char* what);
/// Points as a (N, 3) array.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> to_array(const std::vector<Vec3>& points);

/// @brief A Python callable for a std::function that the library may call, copy or destroy
/// while the GIL is released (a step): the call takes the GIL, the copies share one reference,
/// and the last one drops it under the GIL.
class PythonCallable {
 public:
  explicit PythonCallable(py::function f)
      : f_(new py::function(std::move(f)), [](py::function* p) {
          py::gil_scoped_acquire gil;
          delete p;
        }) {}
  template <typename R, typename... A>
  R call(A... a) const {
    py::gil_scoped_acquire gil;
    return (*f_)(a...).template cast<R>();
  }

 private:
  std::shared_ptr<py::function> f_;
};

/// @brief The fields of a bound struct: each is a read-write attribute, and the struct gets
/// `__init__(**fields)` (unknown names raise TypeError, the values are then checked by
/// `validate`, whose vpc::InvalidArgument becomes ValueError with the library's message),
/// `validate()`, `__repr__` with every field, and copies (copy.copy, copy.deepcopy).
template <typename T>
class Fields {
 public:
  Fields(py::class_<T>& cls, const char* name) : cls_(cls), name_(name) {}

  template <typename M>
  Fields& field(const char* name, M T::*member, const char* doc) {
    cls_.def_readwrite(name, member, doc);
    names_.emplace_back(name);
    return *this;
  }

  /// Defines __init__(**kwargs), validate() and __repr__; `check` throws for a bad value.
  template <typename Check>
  void finish(Check check) {
    const std::vector<std::string> names = names_;
    const std::string type = name_;
    cls_.def(py::init([names, type, check](const py::kwargs& kwargs) {
               T value{};
               set(value, kwargs, names, type);
               check(value);
               return value;
             }),
             ("Every field is optional (keyword arguments only); the defaults are the library's. "
              "Raises TypeError for an unknown field, ValueError for a value out of range."));
    cls_.def(
        "validate", [check](const T& value) { check(value); },
        "Raises ValueError naming the first field out of range.");
    cls_.def("__repr__", [names, type](py::object self) {
      std::string r = type + "(";
      for (std::size_t i = 0; i < names.size(); ++i) {
        r += (i ? ", " : "") + names[i] + "=" +
             py::repr(self.attr(names[i].c_str())).cast<std::string>();
      }
      return r + ")";
    });
    cls_.def("__copy__", [](const T& value) { return T(value); });
    cls_.def("__deepcopy__", [](const T& value, py::dict) { return T(value); });
  }
  void finish() {
    finish([](const T&) {});
  }

 private:
  static void set(T& value,
                  const py::kwargs& kwargs,
                  const std::vector<std::string>& names,
                  const std::string& type) {
    py::object self = py::cast(&value, py::return_value_policy::reference);
    for (const auto& item : kwargs) {
      const std::string key = py::str(item.first);
      bool known = false;
      for (const std::string& n : names) known = known || n == key;
      if (!known) {
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        throw py::type_error(type + "(): no field '" + key + "'; expected one of: " + list);
      }
      self.attr(key.c_str()) = item.second;
    }
  }

  py::class_<T>& cls_;
  std::string name_;
  std::vector<std::string> names_;
};

}  // namespace vpc::python
