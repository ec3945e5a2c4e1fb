// Shared by the *_args fuzz targets: the input bytes are a command line, arguments separated by NUL
// bytes (any other byte, newlines included, stays inside an argument). Each target hands it to its
// app's parse_<app>_args and checks the contract: parsing never throws, never prints or exits; it
// gives options, or help (code 0), or one non-empty line of error with exit_code::usage.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ss/core/exit_codes.hpp"

namespace ss_fuzz {

struct Argv {
  std::vector<std::string> storage;
  std::vector<const char*> ptrs;  // null-terminated like a real argv
  int argc() const { return static_cast<int>(ptrs.size()) - 1; }
  const char* const* argv() const { return ptrs.data(); }
};

inline Argv split_args(const char* program, const std::uint8_t* data, std::size_t size) {
  Argv a;
  a.storage.emplace_back(program);
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      a.storage.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  if (!cur.empty()) a.storage.push_back(cur);
  if (a.storage.size() > 256) a.storage.resize(256);  // a command line, not a megabyte of flags
  for (const auto& s : a.storage) a.ptrs.push_back(s.c_str());
  a.ptrs.push_back(nullptr);
  return a;
}

[[noreturn]] inline void violated(const char* what, const std::string& text) {
  std::fprintf(stderr, "contract violated: %s: '%s'\n", what, text.c_str());
  std::abort();
}

template <class Options>
void check_contract(const ss::ParsedArgs<Options>& p) {
  if (p.options) {
    if (p.exit_code != ss::exit_code::ok || !p.text.empty()) violated("options with a code or text", p.text);
    return;
  }
  if (p.exit_code == ss::exit_code::ok) {
    if (p.text.empty()) violated("empty help", p.text);
    return;
  }
  if (p.exit_code != ss::exit_code::usage) violated("error code other than usage", p.text);
  if (p.text.empty()) violated("empty error message", p.text);
  if (p.text.find('\n') != std::string::npos) violated("error message of more than one line", p.text);
}

}  // namespace ss_fuzz
