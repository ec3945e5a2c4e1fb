// Options structs as Python classes: keyword construction (unknown names refused), check() on
// construction and on demand, and a repr listing every field.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace ss::py_bind {

namespace py = pybind11;

// Sets each keyword on `self` as an attribute; a name not in `fields` raises TypeError.
void set_fields(py::object self, const py::kwargs& kw, const std::vector<std::string>& fields, const char* cls);
std::string fields_repr(const py::object& self, const std::vector<std::string>& fields, const char* cls);

// Adds __init__(**kwargs) (validated by T::check()), check(), __repr__ and a `fields` tuple.
template <class T>
void def_options(py::class_<T>& cls, const char* name, std::vector<std::string> fields) {
  cls.def(py::init([fields, name](const py::kwargs& kw) {
            T o;
            set_fields(py::cast(&o, py::return_value_policy::reference), kw, fields, name);
            o.check();
            return o;
          }))
      .def("check", &T::check, "Raises ValueError naming the field unless every value is valid.")
      .def("__repr__", [fields, name](const py::object& self) { return fields_repr(self, fields, name); })
      .def_property_readonly_static("fields", [fields](const py::object&) {
        py::tuple t(fields.size());
        for (std::size_t i = 0; i < fields.size(); ++i) t[i] = fields[i];
        return t;
      });
}

}  // namespace ss::py_bind
