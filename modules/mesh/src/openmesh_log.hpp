// OpenMesh reports problems on its own streams (omerr, omlog, omout), which print to the
// terminal (std::cerr, std::clog, std::cout). Library code must not print, so while one of our calls into OpenMesh runs, its
// streams go into a string instead (one call at a time: the streams are global).
#pragma once

#include <iostream>
#include <mutex>
#include <sstream>
#include <string>

#include <OpenMesh/Core/System/omstream.hh>

namespace ss::mesh::detail {

class OpenMeshLogCapture {
 public:
  OpenMeshLogCapture() : lock_(mutex()) {
    for (int i = 0; i < 3; ++i) {
      had_cerr_[i] = stream(i).disconnect(std::cerr);
      had_clog_[i] = stream(i).disconnect(std::clog);
      had_cout_[i] = stream(i).disconnect(std::cout);
      stream(i).connect(text_);
    }
  }
  ~OpenMeshLogCapture() {
    for (int i = 0; i < 3; ++i) {
      stream(i).flush();
      stream(i).disconnect(text_);
      if (had_cerr_[i]) stream(i).connect(std::cerr);
      if (had_clog_[i]) stream(i).connect(std::clog);
      if (had_cout_[i]) stream(i).connect(std::cout);
    }
  }
  OpenMeshLogCapture(const OpenMeshLogCapture&) = delete;
  OpenMeshLogCapture& operator=(const OpenMeshLogCapture&) = delete;

  std::string text() {
    for (int i = 0; i < 3; ++i) stream(i).flush();
    return text_.str();
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static OpenMesh::mostream& stream(int i) { return i == 0 ? omerr() : i == 1 ? omlog() : omout(); }

  std::lock_guard<std::mutex> lock_;
  std::ostringstream text_;
  bool had_cerr_[3] = {}, had_clog_[3] = {}, had_cout_[3] = {};
};

}  // namespace ss::mesh::detail
