// The studio's HTTP server (cpp-httplib): the page's files and the JSON/PNG API below /api (the
// API table is in README.md). Every refusal is a 4xx with a one-line text/plain reason; no handler
// lets an exception out, so no request can stop the server.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "catalog.hpp"
#include "static_files.hpp"
#include "studio_limits.hpp"

namespace ss::studio {

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = any free port
  std::filesystem::path work;  // the sessions' folders go here
  Limits limits;
};

class Server {
 public:
  Server(ServerConfig config, Catalog catalog, StaticFiles files);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the address; returns the port (the chosen one for port 0). Throws std::runtime_error
  // naming the address when it cannot be bound.
  int bind();
  // Serves until stop(); the caller's thread runs the accept loop.
  void serve();
  // Safe from any thread (not from a signal handler): stops accepting, lets the requests running
  // finish, closes every session.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ss::studio
