#include "session_table.hpp"

#include <random>

#include "http_error.hpp"

namespace ss::studio {

std::string random_session_id() {
  static std::mutex mutex;
  static std::random_device device;  // /dev/urandom
  std::lock_guard lock(mutex);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t bits = device();
    for (int k = 0; k < 8; ++k, bits >>= 4) id += kHex[bits & 15];
  }
  return id;
}

bool is_session_id(const std::string& id) {
  return id.size() == 32 && id.find_first_not_of("0123456789abcdef") == std::string::npos;
}

SessionTable::SessionTable(std::filesystem::path work, const Catalog& catalog, const Limits& limits)
    : work_(std::move(work)), catalog_(catalog), limits_(limits), gates_(limits.workers) {}

SessionTable::~SessionTable() { close_all(); }

std::shared_ptr<Session> SessionTable::create() {
  {
    std::lock_guard lock(mutex_);
    if (sessions_.size() >= static_cast<std::size_t>(limits_.sessions)) {
      throw HttpError(503, "the studio has " + std::to_string(limits_.sessions) +
                               " sessions open (--sessions): close a tab or wait for one to expire");
    }
  }
  const std::string id = random_session_id();
  auto session = std::make_shared<Session>(id, work_ / id, catalog_, limits_, gates_);
  std::lock_guard lock(mutex_);
  if (sessions_.size() >= static_cast<std::size_t>(limits_.sessions)) {
    throw HttpError(503, "the studio has " + std::to_string(limits_.sessions) + " sessions open (--sessions)");
  }
  sessions_.emplace(id, session);
  return session;
}

std::shared_ptr<Session> SessionTable::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = is_session_id(id) ? sessions_.find(id) : sessions_.end();
  if (it == sessions_.end()) throw HttpError(404, "no session '" + id.substr(0, 40) + "' (closed, expired or never opened): reload the page");
  it->second->touch();
  return it->second;
}

bool SessionTable::close(const std::string& id) {
  std::shared_ptr<Session> gone;
  {
    std::lock_guard lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return false;
    gone = std::move(it->second);
    sessions_.erase(it);
  }
  gone->close();
  return true;
}

int SessionTable::expire() {
  const auto cutoff = Session::Clock::now() - std::chrono::duration_cast<Session::Clock::duration>(
                                                  std::chrono::duration<double, std::ratio<60>>(limits_.idle_minutes));
  std::vector<std::shared_ptr<Session>> gone;
  {
    std::lock_guard lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      if (it->second->last_used() < cutoff) {
        gone.push_back(std::move(it->second));
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& s : gone) s->close();
  return static_cast<int>(gone.size());
}

void SessionTable::close_all() {
  std::map<std::string, std::shared_ptr<Session>> gone;
  {
    std::lock_guard lock(mutex_);
    gone.swap(sessions_);
  }
  for (auto& [id, s] : gone) s->close();
}

std::size_t SessionTable::size() const {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

}  // namespace ss::studio
