// A request the studio refuses, with the HTTP status and the one-line reason the client sees.
#pragma once

#include <stdexcept>
#include <string>

namespace ss::studio {

class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& reason) : std::runtime_error(reason), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

// A full-image search stopped because a newer one (or the session's end) replaced it.
class Superseded : public HttpError {
 public:
  Superseded() : HttpError(409, "superseded by a newer request of this session") {}
};

}  // namespace ss::studio
