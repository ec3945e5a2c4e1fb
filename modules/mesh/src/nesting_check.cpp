// COLLADA and FBX files checked for how deeply they nest before assimp reads them: assimp follows
// a scene's node tree by recursion, so a small file of a few hundred thousand nested nodes would
// overflow the stack. Legitimate scenes nest a few levels; we refuse more than kMaxSceneDepth.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "formats.hpp"
#include "ss/core/check.hpp"

namespace ss::mesh::detail {

namespace {

[[noreturn]] void too_deep(const std::string& path, const char* what) {
  fail_input("mesh", path, std::string(what) + " nest more than " + std::to_string(kMaxSceneDepth) + " levels deep");
}

// XML: the depth of elements, skipping comments, CDATA, declarations and quoted attribute values.
void check_xml(std::string_view s, const std::string& path) {
  std::size_t depth = 0;
  for (std::size_t i = s.find('<'); i != std::string_view::npos; i = s.find('<', i)) {
    if (s.compare(i, 4, "<!--") == 0) {
      i = s.find("-->", i);
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      i = s.find("]]>", i);
    } else if (i + 1 < s.size() && (s[i + 1] == '?' || s[i + 1] == '!')) {
      i = s.find('>', i);
    } else if (i + 1 < s.size() && s[i + 1] == '/') {
      if (depth > 0) --depth;
      i = s.find('>', i);
    } else {
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < s.size(); ++j) {
        if (quote) {
          if (s[j] == quote) quote = 0;
        } else if (s[j] == '"' || s[j] == '\'') {
          quote = s[j];
        } else if (s[j] == '>') {
          break;
        }
      }
      if (j >= s.size()) return;  // an unfinished tag: assimp's parser refuses the file
      if (s[j - 1] != '/' && ++depth > kMaxSceneDepth) too_deep(path, "its XML elements");
      i = j;
    }
    if (i == std::string_view::npos) return;
  }
}

// ASCII FBX: the depth of braces outside quoted strings and comments.
void check_fbx_text(std::string_view s, const std::string& path) {
  std::size_t depth = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"') {
      i = s.find('"', i + 1);
      if (i == std::string_view::npos) return;
    } else if (c == ';') {
      i = s.find('\n', i);
      if (i == std::string_view::npos) return;
    } else if (c == '{') {
      if (++depth > kMaxSceneDepth) too_deep(path, "its FBX records");
    } else if (c == '}' && depth > 0) {
      --depth;
    }
  }
}

// Binary FBX: a record is (end offset, property count, property bytes, name length, name,
// properties, nested records ended by a null record); offsets are 64-bit from version 7500.
void check_fbx_binary(const std::vector<unsigned char>& b, const std::string& path) {
  if (b.size() < 27) return;  // assimp refuses it
  std::uint32_t version;
  std::memcpy(&version, &b[23], 4);
  const bool wide = version >= 7500;
  const std::size_t header = wide ? 25 : 13;
  const auto field = [&](std::size_t at) -> std::uint64_t {
    if (wide) {
      std::uint64_t v;
      std::memcpy(&v, &b[at], 8);
      return v;
    }
    std::uint32_t v;
    std::memcpy(&v, &b[at], 4);
    return v;
  };
  std::vector<std::uint64_t> ends;  // end offsets of the records we are inside
  std::uint64_t at = 27;
  while (at + header <= b.size()) {
    while (!ends.empty() && at >= ends.back()) ends.pop_back();
    const std::uint64_t end = field(at), properties = field(at + (wide ? 16 : 8));
    if (end == 0) {  // a null record: the end of a nested list (or of the file)
      at += header;
      continue;
    }
    const std::uint64_t children = at + header + b[at + header - 1] + properties;
    if (end <= at || end > b.size() || children > end) return;  // corrupted: assimp refuses it
    if (children < end) {
      ends.push_back(end);
      if (ends.size() > kMaxSceneDepth) too_deep(path, "its FBX records");
      at = children;
    } else {
      at = end;
    }
  }
}

}  // namespace

void check_nesting(const std::vector<unsigned char>& bytes, const std::string& ext, const std::string& path) {
  const std::string_view s(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (ext == "dae") check_xml(s, path);
  if (ext == "fbx") {
    if (s.substr(0, 18) == "Kaydara FBX Binary") check_fbx_binary(bytes, path);
    else check_fbx_text(s, path);
  }
}

}  // namespace ss::mesh::detail
