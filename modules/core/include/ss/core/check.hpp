// Argument checks that throw a message naming the argument, its value and what was expected.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ss {

// Bad input from a user (a file, a flag, an array from Python). Derives from invalid_argument so
// that one catch handles every refusal and pybind11 turns it into ValueError.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The run was interrupted (SIGINT/SIGTERM) and stopped cleanly; see ss/core/cancel.hpp.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

template <class T>
std::string to_display(const T& value) {
  std::ostringstream os;
  if constexpr (std::is_same_v<T, bool>) {
    os << (value ? "true" : "false");
  } else if constexpr (std::is_convertible_v<T, std::string_view>) {
    os << '\'' << std::string_view(value) << '\'';
  } else {
    os << value;
  }
  return os.str();
}

// "window = 4: expected an odd number from 1 to 31"
[[noreturn]] inline void fail_arg(std::string_view name, std::string_view value,
                                  std::string_view expected) {
  std::string msg;
  msg.append(name).append(" = ").append(value).append(": expected ").append(expected);
  throw std::invalid_argument(msg);
}

template <class T>
void check_arg(bool ok, std::string_view name, const T& value, std::string_view expected) {
  if (!ok) fail_arg(name, to_display(value), expected);
}

// Refusal of a file: "image 'scan.jpg': truncated JPEG (no end-of-image marker)"
[[noreturn]] inline void fail_input(std::string_view what, std::string_view path,
                                    std::string_view problem) {
  std::string msg;
  msg.append(what).append(" '").append(path).append("': ").append(problem);
  throw InputError(msg);
}

}  // namespace ss
