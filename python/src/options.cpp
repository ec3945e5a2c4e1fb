#include "options.hpp"

#include <algorithm>

namespace ss::py_bind {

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

}  // namespace ss::py_bind
