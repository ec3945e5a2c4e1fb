#include "options.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ss/core/check.hpp"

namespace ss::py_bind {

namespace fields = ss::fields;

void set_fields(py::object self, const py::kwargs& kw, const std::vector<std::string>& fields, const char* cls) {
  for (const auto& [key, value] : kw) {
    const std::string k = py::cast<std::string>(key);
    if (std::find(fields.begin(), fields.end(), k) == fields.end()) {
      std::string known;
      for (const auto& f : fields) known += (known.empty() ? "" : ", ") + f;
      throw py::type_error(std::string(cls) + "() has no field '" + k + "'; fields: " + known);
    }
    py::setattr(self, key, value);
  }
}

std::string fields_repr(const py::object& self, const std::vector<std::string>& fields, const char* cls) {
  std::string s = std::string(cls) + "(";
  for (std::size_t i = 0; i < fields.size(); ++i) {
    s += (i ? ", " : "") + fields[i] + "=" + std::string(py::repr(self.attr(fields[i].c_str())));
  }
  return s + ")";
}

py::object to_python(const fields::Value& v) {
  if (const auto* b = std::get_if<bool>(&v)) return py::bool_(*b);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return py::int_(*i);
  if (const auto* c = std::get_if<std::uint64_t>(&v)) return py::int_(*c);
  if (const auto* d = std::get_if<double>(&v)) return py::float_(*d);
  return py::str(std::string(std::get<std::string_view>(v)));
}

fields::Value from_python(const py::handle& value, fields::Kind kind, const char* cls, std::string_view name) {
  PyObject* p = value.ptr();
  const bool is_bool = PyBool_Check(p) || std::string(Py_TYPE(p)->tp_name) == "numpy.bool_";
  const bool is_int = !is_bool && PyIndex_Check(p);
  const auto wrong = [&](const char* expected) {
    return py::type_error(std::string(cls) + "." + std::string(name) + ": expected " + expected + ", got " +
                          std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  };
  switch (kind) {
    case fields::Kind::Bool:
      if (is_bool) return py::cast<bool>(value);
      if (is_int) {  // 0 and 1, as pybind11's own bool attributes take them
        const long long v = PyLong_AsLongLong(py::reinterpret_steal<py::int_>(PyNumber_Index(p)).ptr());
        if (v == 0 || v == 1) return v == 1;
      }
      throw wrong("bool");
    case fields::Kind::Int:
    case fields::Kind::Count: {
      if (!is_int) throw wrong("int");
      const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(p));
      int overflow = 0;
      const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
      if (kind == fields::Kind::Int) {
        if (overflow || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
          ss::fail_arg(name, std::string(py::str(py::handle(i))), "an integer that fits an int");
        }
        return static_cast<std::int64_t>(v);
      }
      if (overflow < 0 || (!overflow && v < 0)) ss::fail_arg(name, std::string(py::str(py::handle(i))), "a whole number, 0 or more");
      const unsigned long long u = PyLong_AsUnsignedLongLong(i.ptr());
      if (PyErr_Occurred()) {
        PyErr_Clear();
        ss::fail_arg(name, std::string(py::str(py::handle(i))), "a whole number below 2**64");
      }
      return static_cast<std::uint64_t>(u);
    }
    case fields::Kind::Real:
      if (is_bool || !(is_int || PyFloat_Check(p) || PyNumber_Check(p))) throw wrong("float");
      return py::cast<double>(value);
    case fields::Kind::Choice:
    case fields::Kind::Text:
      throw wrong("str");  // def_registry passes the text of a str straight to the field
  }
  throw wrong("a value");
}

py::dict field_dict(const fields::Spec& spec, fields::Kind kind, const std::string& flag, const fields::Value& def) {
  const bool number = kind == fields::Kind::Int || kind == fields::Kind::Count || kind == fields::Kind::Real;
  const auto bound = [&](double x) -> py::object { return number && std::isfinite(x) ? py::object(py::float_(x)) : py::none(); };
  py::dict d;
  d["name"] = std::string(spec.name);
  d["flag"] = flag;
  d["type"] = std::string(fields::to_string(kind));
  d["default"] = to_python(def);
  d["min"] = bound(spec.range.min);
  d["max"] = bound(spec.range.max);
  d["min_open"] = number && spec.range.min_open;
  d["max_open"] = number && spec.range.max_open;
  d["odd"] = spec.range.odd;
  d["group"] = std::string(spec.group);
  d["help"] = std::string(spec.help);
  d["expected"] = std::string(spec.expected);
  if (kind == fields::Kind::Choice || kind == fields::Kind::Text) {
    py::list c;
    for (const auto n : spec.choices) c.append(std::string(n));
    d["choices"] = c;
  } else {
    d["choices"] = py::none();
  }
  return d;
}

}  // namespace ss::py_bind
