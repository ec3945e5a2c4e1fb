#include "cli.hpp"

#include <filesystem>

#include "ss/apps/command_line.hpp"

namespace ss::apps {

namespace {

namespace fs = std::filesystem;

AppInfo app_info() {
  AppInfo info;
  info.name = "ss_studio";
  info.summary =
      "Serve the studio: a page to calibrate a drawing, tune the synthesis and preview a mesh in its style, "
      "on this machine (127.0.0.1) unless --host says otherwise. Prints its URL, then serves until SIGINT or SIGTERM.";
  info.usage = "ss_studio [--port 8080] [--host 127.0.0.1] [--data DIR] [flags]";
  info.exit_codes = {ss::exit_code::ok, ss::exit_code::failure, ss::exit_code::usage, ss::exit_code::interrupted};
  info.examples = {"ss_studio --port 8080", "ss_studio --port 0 --work /tmp/studio --sessions 4"};
  return info;
}

void require_folder(const std::string& flag, const std::string& path) {
  std::error_code ec;
  if (!path.empty() && !fs::is_directory(path, ec)) throw ss::UsageError(flag + " '" + path + "': not a folder");
}

}  // namespace

ss::ParsedArgs<StudioArgs> parse_studio_args(int argc, const char* const* argv) {
  StudioArgs a;
  CommandLine cli(app_info());
  cli.group("Server");
  cli.text("--host", a.host, "ADDRESS", "address to listen on; another than 127.0.0.1 opens the studio to the network",
           "127.0.0.1");
  cli.number("--port", a.port, "port to listen on, 0 = any free one", {.min = 0, .max = 65535}, "a port from 0 to 65535");
  cli.group("Input");
  cli.text("--data", a.data, "DIR", "the bundled styles/ and meshes/ (default: the installed or build tree's data)");
  cli.text("--web", a.web, "DIR", "the page's folder (default: web/ beside the program, or studio/ in the data)");
  cli.group("Output");
  cli.text("--work", a.work, "DIR",
           "working folder for the sessions' uploads and exports: a new or empty folder, removed on exit "
           "(default: a new one under the temporary folder)");
  cli.group("Limits");
  cli.fields(ss::studio::limit_fields(), a.limits);
  return cli.parse<StudioArgs>(argc, argv, [&] {
    if (a.host.empty()) throw ss::UsageError("--host: expected an address, e.g. 127.0.0.1");
    a.limits.check();
    require_folder("--data", a.data);
    require_folder("--web", a.web);
    std::error_code ec;
    if (!a.work.empty() && fs::exists(a.work, ec) && (!fs::is_directory(a.work, ec) || !fs::is_empty(a.work, ec))) {
      throw ss::UsageError("--work '" + a.work + "': exists and is not an empty folder (the studio removes it on exit)");
    }
    if (!a.work.empty() && !fs::exists(a.work, ec) && !fs::is_directory(fs::absolute(a.work).parent_path(), ec)) {
      throw ss::UsageError("--work '" + a.work + "': its parent folder does not exist");
    }
    return std::move(a);
  });
}

}  // namespace ss::apps
