// Options structs as Python classes: keyword construction (unknown names refused), check() on
// construction and on demand, and a repr listing every field. A struct with a field registry
// (ss/core/fields.hpp) gets its attributes from it (def_registry): the same names, kinds, enums as
// their names, and field_info() describing each field for a UI.
#pragma once

#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "ss/core/fields.hpp"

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

// A registry value as Python: bool, int, float or str (a choice's name).
py::object to_python(const ss::fields::Value& v);
// A Python value for a field of `kind`: bool for Bool, int for Int and Count, int or float for
// Real (a Choice's or Text's str is handled by def_registry); anything else raises TypeError naming
// "<cls>.<name>", an int out of range ValueError naming the field.
ss::fields::Value from_python(const py::handle& value, ss::fields::Kind kind, const char* cls, std::string_view name);
// {"name", "flag", "type", "default", "min", "max", "min_open", "max_open", "odd", "group", "help",
// "expected", "choices"} for one field (min and max None when unbounded, choices None unless a
// choice's names or a text's forms).
py::dict field_dict(const ss::fields::Spec& spec, ss::fields::Kind kind, const std::string& flag, const ss::fields::Value& def);

// One property per registry field, then def_options over their names, and a static field_info()
// listing field_dict() of each, in the registry's order.
template <class T>
void def_registry(py::class_<T>& cls, const char* name, std::span<const ss::fields::Field<T>> registry) {
  std::vector<std::string> names;
  for (const ss::fields::Field<T>& f : registry) {
    const ss::fields::Field<T>* field = &f;
    names.emplace_back(f.name);
    cls.def_property(
        std::string(f.name).c_str(), [field](const T& o) { return to_python(field->get(o)); },
        [field, name](T& o, const py::handle& v) {
          const bool named = field->kind == ss::fields::Kind::Choice || field->kind == ss::fields::Kind::Text;
          if (named && PyUnicode_Check(v.ptr())) {
            const std::string text = py::cast<std::string>(v);  // set() finds the registry's own name
            field->set(o, std::string_view(text));
          } else {
            field->set(o, from_python(v, field->kind, name, field->name));
          }
        },
        std::string(f.help).c_str());
  }
  def_options(cls, name, names);
  cls.def_static(
      "field_info",
      [registry] {
        py::list out;
        const T defaults{};
        for (const auto& f : registry) out.append(field_dict(f, f.kind, "--" + f.flag_name(), f.get(defaults)));
        return out;
      },
      "One dict per field, in declaration order: name, flag (the CLI's), type (bool, int, count, real, "
      "choice, text), default, min, max (None when unbounded), min_open, max_open, odd, group, help, expected "
      "(the range in words) and choices (the accepted names of a choice or the forms of a text, else None).");
}

}  // namespace ss::py_bind
