// The open sessions, one per tab: created on the page's first request, found by an id of 128
// random bits (a tab cannot reach another's state without it), closed by the page on leaving or
// after limits.idle_minutes unused. At most limits.sessions are open at once, each in its own
// folder of the working folder.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "catalog.hpp"
#include "session.hpp"
#include "studio_limits.hpp"
#include "worker_gate.hpp"

namespace ss::studio {

class SessionTable {
 public:
  SessionTable(std::filesystem::path work, const Catalog& catalog, const Limits& limits);
  ~SessionTable();  // closes every session

  // A new session. Throws HttpError 503 when limits.sessions are open.
  std::shared_ptr<Session> create();
  // The session of `id`, marked as used now; HttpError 404 when there is none (or it expired).
  std::shared_ptr<Session> find(const std::string& id);
  // Closes it (a request still running on it finishes, then its folder goes). False when unknown.
  bool close(const std::string& id);
  // Closes the sessions unused for limits.idle_minutes; returns how many.
  int expire();
  void close_all();
  std::size_t size() const;

 private:
  std::filesystem::path work_;
  const Catalog& catalog_;
  const Limits limits_;
  WorkerGates gates_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Session>> sessions_;
};

// 32 lowercase hex digits from the system's random source.
std::string random_session_id();
// Whether `id` has that form (nothing else is looked up, nor becomes a path).
bool is_session_id(const std::string& id);

}  // namespace ss::studio
