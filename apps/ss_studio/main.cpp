// ss_studio [--port 8080] [--host 127.0.0.1] [--data DIR] [flags]
// Serves the studio's page and API (server.hpp) until SIGINT or SIGTERM, then lets the requests
// under way finish, closes the sessions and removes the working folder. Prints its URL first.
// Exit codes (ss/core/exit_codes.hpp): 0 ok (--help, --version), 1 the address cannot be bound or
// another failure, 2 bad flags, 5 stopped by SIGINT or SIGTERM (nothing left in the working folder).
// The command line is parsed by cli.cpp.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <pthread.h>
#include <signal.h>

#include <opencv2/core/utils/logger.hpp>

#include "cli.hpp"
#include "server.hpp"
#include "ss/core/data_paths.hpp"

namespace fs = std::filesystem;

namespace {

// The working folder: the one given (created when missing), else a new one under the temporary folder.
fs::path make_work_folder(const std::string& given) {
  if (!given.empty()) {
    fs::create_directories(given);
    return fs::absolute(given);
  }
  std::string pattern = (fs::temp_directory_path() / "ss_studio.XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a working folder in " + fs::temp_directory_path().string());
  return pattern;
}

int run(int argc, char** argv) {
  const auto parsed = ss::apps::parse_studio_args(argc, argv);
  if (!parsed.options) return ss::finish_parse("ss_studio", parsed);
  const ss::apps::StudioArgs& a = *parsed.options;

  const std::optional<fs::path> data = a.data.empty() ? ss::bundled_data_dir() : std::optional<fs::path>(a.data);
  if (!data) throw ss::UsageError("no bundled data found (share/stylespheres above the program): give --data DIR");
  ss::studio::Catalog catalog = ss::studio::Catalog::scan(*data);
  ss::studio::StaticFiles files = ss::studio::StaticFiles::read(ss::studio::find_web_folder(a.web, *data));

  // Signals are taken by one thread with sigwait, so that stopping runs as ordinary code.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  const fs::path work = make_work_folder(a.work);
  int code = ss::exit_code::interrupted;
  try {
    ss::studio::Server server({a.host, a.port, work, a.limits}, std::move(catalog), std::move(files));
    const int port = server.bind();
    const std::string host = a.host.find(':') != std::string::npos ? "[" + a.host + "]" : a.host;
    std::printf("ss_studio: http://%s:%d/\n", host.c_str(), port);
    std::fflush(stdout);
    std::thread waiter([&] {
      int sig = 0;
      sigwait(&stop_signals, &sig);
      server.stop();
    });
    server.serve();
    pthread_kill(waiter.native_handle(), SIGTERM);  // wakes the waiter if serve() ended on its own
    waiter.join();
  } catch (...) {
    std::error_code ec;
    fs::remove_all(work, ec);
    throw;
  }
  std::error_code ec;
  fs::remove_all(work, ec);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  return ss::run_app("ss_studio", [&] { return run(argc, argv); });
}
