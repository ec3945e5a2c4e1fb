#include "server.hpp"

#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "http_error.hpp"
#include "session_table.hpp"
#include "settings.hpp"
#include "ss/apps/command_line.hpp"
#include "ss/core/fields_json.hpp"

// Last: through <resolv.h> it defines the macro _res, which Eigen's headers use as a name.
#include <httplib.h>

namespace ss::studio {

namespace {

using Request = httplib::Request;
using Response = httplib::Response;

constexpr std::size_t kMaxJsonBytes = 64 << 10;
constexpr int kMaxJsonDepth = 8;
const std::string kId = "/api/sessions/([^/]+)";

// A one-line reason: the first line, without the working folder's path.
std::string reason(std::string text, const std::string& work) {
  for (std::size_t at; !work.empty() && (at = text.find(work)) != std::string::npos;) text.erase(at, work.size() + 1);
  return ss::apps::one_line(std::move(text));
}

void refuse(Response& res, int status, const std::string& why) {
  res.status = status;
  res.set_content(why + "\n", "text/plain; charset=utf-8");
}

// The request body as JSON: bounded in size and nesting before the parser sees it.
nlohmann::json body_json(const Request& req) {
  if (req.body.empty()) return nlohmann::json::object();
  if (req.body.size() > kMaxJsonBytes) throw HttpError(413, "request body: over 64 KiB of JSON");
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < req.body.size(); ++i) {
    const char c = req.body[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) throw HttpError(400, "request body: JSON nested deeper than 8");
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  try {
    return nlohmann::json::parse(req.body);
  } catch (const nlohmann::json::exception& e) {
    throw HttpError(400, std::string("request body: not JSON (") + e.what() + ")");
  }
}

void send_png(Response& res, std::vector<unsigned char> png, const std::string& download = "") {
  res.set_content(std::string(png.begin(), png.end()), "image/png");
  res.set_header("Cache-Control", "no-store");
  if (!download.empty()) res.set_header("Content-Disposition", "attachment; filename=\"" + download + "\"");
}

void send_json(Response& res, const nlohmann::json& j) {
  res.set_content(j.dump(), "application/json");
  res.set_header("Cache-Control", "no-store");
}

void send_render(Response& res, Rendered r, const std::string& download = "") {
  res.set_header("X-Render-Ms", std::to_string(r.render_ms));
  res.set_header("X-Synthesis-Ms", std::to_string(r.synthesis_ms));
  res.set_header("X-Encode-Ms", std::to_string(r.encode_ms));
  res.set_header("X-Size", std::to_string(r.width) + "x" + std::to_string(r.height));
  send_png(res, std::move(r.png), download);
}

Purpose parse_purpose(const Request& req) {
  const std::string p = req.has_param("purpose") ? req.get_param_value("purpose") : "view";
  if (p == "preview") return Purpose::Preview;
  if (p == "view") return Purpose::View;
  throw HttpError(400, "purpose = '" + p + "': expected preview or view");
}

// ?frames=N&degrees=D&fps=F, each optional (TurntableRequest's defaults).
TurntableRequest parse_turntable(const Request& req) {
  TurntableRequest t;
  const auto number = [&](const char* key, auto& value) {
    if (!req.has_param(key)) return;
    const std::string text = req.get_param_value(key);
    std::size_t used = 0;
    try {
      if constexpr (std::is_same_v<std::decay_t<decltype(value)>, int>) value = std::stoi(text, &used);
      else value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size()) throw HttpError(400, std::string(key) + " = '" + text + "': expected a number");
  };
  number("frames", t.frames);
  number("degrees", t.degrees);
  number("fps", t.fps);
  return t;
}

// A file name for a download: the mesh's and style's names, letters, digits, '_', '-' and '.' only.
std::string download_name(const nlohmann::json& state) {
  std::string mesh = state.value("mesh", "mesh"), style = state.value("style", "style");
  std::string name = mesh.substr(0, mesh.rfind('.')) + "_" + style + ".png";
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  }
  return name;
}

}  // namespace

struct Server::Impl {
  ServerConfig config;
  Catalog catalog;
  StaticFiles files;
  SessionTable sessions;
  httplib::Server http;
  int port = 0;
  std::mutex reaper_mutex;
  std::condition_variable reaper_wake;
  bool stopping = false;
  std::thread reaper;

  Impl(ServerConfig c, Catalog cat, StaticFiles f)
      : config(std::move(c)), catalog(std::move(cat)), files(std::move(f)),
        sessions(config.work, catalog, config.limits) {}

  // Runs a handler and turns whatever it throws into a status and a one-line reason.
  template <class Fn>
  void guarded(const Request& req, Response& res, Fn&& fn) {
    try {
      fn(req, res);
    } catch (const HttpError& e) {
      refuse(res, e.status(), reason(e.what(), config.work.string()));
    } catch (const std::bad_alloc&) {
      refuse(res, 503, "out of memory: try a smaller drawing, mesh or image");
    } catch (const std::invalid_argument& e) {  // ss::InputError, the options' check(), the decoders
      refuse(res, 400, reason(e.what(), config.work.string()));
    } catch (const std::exception& e) {
      refuse(res, 500, "internal error: " + reason(e.what(), config.work.string()));
      std::fprintf(stderr, "ss_studio: %s %s: %s\n", req.method.c_str(), req.path.c_str(), e.what());
    } catch (...) {
      refuse(res, 500, "internal error");
    }
  }

  // Adds a route whose handler is guarded.
  template <class Fn>
  void route(const std::string& method, const std::string& pattern, Fn fn) {
    auto handler = [this, fn](const Request& req, Response& res) { guarded(req, res, fn); };
    if (method == "GET") http.Get(pattern, handler);
    else if (method == "POST") http.Post(pattern, handler);
    else if (method == "DELETE") http.Delete(pattern, handler);
  }

  std::shared_ptr<Session> session(const Request& req) { return sessions.find(req.matches[1]); }

  // Requests must name this server: a page elsewhere that points a name of its own at 127.0.0.1
  // (DNS rebinding) gets nothing, and cross-site writes are refused.
  bool host_allowed(const Request& req) const {
    const bool loopback = config.host == "127.0.0.1" || config.host == "localhost" || config.host == "::1";
    if (!loopback) return true;
    const std::string host = req.get_header_value("Host"), p = ":" + std::to_string(port);
    return host == "127.0.0.1" + p || host == "localhost" + p || host == "[::1]" + p;
  }
  bool origin_allowed(const Request& req) const {
    if (req.method == "GET" || req.method == "HEAD" || !req.has_header("Origin")) return true;
    return req.get_header_value("Origin") == "http://" + req.get_header_value("Host");
  }

  void routes();
};

void Server::Impl::routes() {
  http.set_pre_routing_handler([this](const Request& req, Response& res) {
    if (!host_allowed(req)) {
      refuse(res, 403, "Host '" + reason(req.get_header_value("Host"), "") + "' is not this studio's address");
      return httplib::Server::HandlerResponse::Handled;
    }
    if (!origin_allowed(req)) {
      refuse(res, 403, "Origin '" + reason(req.get_header_value("Origin"), "") + "' is not this studio's page");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib's own refusals (unknown route, malformed request, a body over the cap) get a reason too.
  http.set_error_handler([](const Request&, Response& res) {
    if (!res.body.empty()) return;
    const std::string why = res.status == 404   ? "no such page or API route"
                            : res.status == 413 ? "request body over the studio's upload cap"
                                                : "bad request (HTTP " + std::to_string(res.status) + ")";
    refuse(res, res.status, why);
  });

  route("GET", "/api/info", [this](const Request&, Response& res) {
    nlohmann::json info = describe_settings();
    info["version"] = std::string(ss::apps::version());
    info["styles"] = catalog.styles();
    info["meshes"] = catalog.meshes();
    info["mesh_extensions"] = studio_mesh_extensions();
    info["limits"] = ss::fields::to_json(limit_fields(), config.limits);
    info["panels"] = {"lit-sphere", "paper", "default", "full-flann"};
    send_json(res, info);
  });
  route("POST", "/api/sessions", [this](const Request&, Response& res) {
    res.status = 201;
    send_json(res, sessions.create()->state());
  });
  route("GET", kId, [this](const Request& req, Response& res) { send_json(res, session(req)->state()); });
  const auto close = [this](const Request& req, Response& res) {
    if (!sessions.close(req.matches[1])) throw HttpError(404, "no such session");
    res.status = 204;
  };
  route("DELETE", kId, close);
  route("POST", kId + "/close", close);  // navigator.sendBeacon can only POST

  route("POST", kId + "/style", [this](const Request& req, Response& res) {
    if (!req.has_param("name")) throw HttpError(400, "style: give ?name= one of the bundled styles");
    send_json(res, session(req)->use_style(req.get_param_value("name")));
  });
  route("POST", kId + "/drawing", [this](const Request& req, Response& res) {
    if (req.body.empty()) throw HttpError(400, "drawing: the request body is empty (send the image file)");
    send_json(res, session(req)->upload_drawing(req.body));
  });
  route("POST", kId + "/ellipse", [this](const Request& req, Response& res) {
    send_json(res, session(req)->correct_ellipse(body_json(req)));
  });
  route("GET", kId + "/overlay.png", [this](const Request& req, Response& res) { send_png(res, session(req)->overlay_png()); });
  route("GET", kId + "/atlas.png", [this](const Request& req, Response& res) { send_png(res, session(req)->atlas_png()); });
  route("GET", kId + "/export/atlas.json", [this](const Request& req, Response& res) {
    const AtlasExport a = session(req)->export_atlas();
    res.set_content(a.json, "application/json");
    res.set_header("Content-Disposition", "attachment; filename=\"" + a.json_name + "\"");
  });
  route("GET", kId + "/export/atlas.png", [this](const Request& req, Response& res) {
    AtlasExport a = session(req)->export_atlas();
    send_png(res, std::move(a.png), a.png_name);
  });
  route("GET", kId + "/export/atlas_paper.png", [this](const Request& req, Response& res) {
    AtlasExport a = session(req)->export_atlas();
    if (a.paper_name.empty()) throw HttpError(404, "this session's atlas has no paper sample");
    send_png(res, std::move(a.paper), a.paper_name);
  });

  route("POST", kId + "/mesh", [this](const Request& req, Response& res) {
    const auto s = session(req);
    if (req.has_param("name")) return send_json(res, s->use_mesh(req.get_param_value("name")));
    if (!req.has_param("ext")) throw HttpError(400, "mesh: give ?name= a bundled mesh, or ?ext= and the file as the body");
    if (req.body.empty()) throw HttpError(400, "mesh: the request body is empty (send the mesh file)");
    send_json(res, s->upload_mesh(req.body, req.get_param_value("ext")));
  });

  route("POST", kId + "/render", [this](const Request& req, Response& res) {
    const auto s = session(req);
    send_render(res, s->render(parse_settings(body_json(req)), parse_purpose(req)));
  });
  route("POST", kId + "/export.png", [this](const Request& req, Response& res) {
    const auto s = session(req);
    send_render(res, s->render(parse_settings(body_json(req)), Purpose::Export), download_name(s->state()));
  });
  route("POST", kId + "/compare/([^/]+)", [this](const Request& req, Response& res) {
    const auto s = session(req);
    send_render(res, s->compare(parse_settings(body_json(req)), parse_panel(req.matches[2].str())));
  });
  route("GET", kId + "/progress", [this](const Request& req, Response& res) { send_json(res, session(req)->progress()); });
  route("POST", kId + "/export/turntable", [this](const Request& req, Response& res) {
    const auto s = session(req);
    TurntableExport t = s->export_turntable(parse_settings(body_json(req)), parse_turntable(req));
    res.set_content(std::string(t.mp4.begin(), t.mp4.end()), "video/mp4");
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Frames", std::to_string(t.frames));
    res.set_header("X-Export-Ms", std::to_string(t.ms));
    std::string name = download_name(s->state());
    name = name.substr(0, name.size() - 4) + "_turntable.mp4";  // download_name ends in .png
    res.set_header("Content-Disposition", "attachment; filename=\"" + name + "\"");
  });

  // The page: only the files read at start, by their exact path.
  http.Get(".*", [this](const Request& req, Response& res) {
    const StaticFile* f = files.find(req.path);
    if (!f) return refuse(res, 404, "no such file");
    res.set_content(f->body, f->content_type.c_str());
    res.set_header("Cache-Control", "no-cache");
  });
}

Server::Server(ServerConfig config, Catalog catalog, StaticFiles files)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(catalog), std::move(files))) {
  Impl& m = *impl_;
  const Limits& l = m.config.limits;
  m.http.new_task_queue = [n = static_cast<std::size_t>(std::min(64, 8 + 2 * l.sessions))] { return new httplib::ThreadPool(n); };
  m.http.set_payload_max_length((static_cast<std::size_t>(std::max(l.drawing_mib, l.mesh_mib)) << 20) + 4096);
  m.http.set_keep_alive_timeout(5);
  m.http.set_read_timeout(30);
  m.http.set_write_timeout(30);
  m.http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                              {"Content-Security-Policy",
                               "default-src 'self'; img-src 'self' blob: data:; style-src 'self'; script-src 'self'; "
                               "connect-src 'self'; frame-ancestors 'none'; form-action 'none'"},
                              {"Referrer-Policy", "no-referrer"},
                              {"Cross-Origin-Resource-Policy", "same-origin"}});
  m.routes();
}

Server::~Server() {
  stop();
  if (impl_->reaper.joinable()) impl_->reaper.join();
}

int Server::bind() {
  Impl& m = *impl_;
  m.port = m.config.port == 0 ? m.http.bind_to_any_port(m.config.host)
                              : (m.http.bind_to_port(m.config.host, m.config.port) ? m.config.port : -1);
  if (m.port <= 0) {
    throw std::runtime_error("cannot listen on " + m.config.host + ":" + std::to_string(m.config.port) +
                             " (in use, or not an address of this machine)");
  }
  return m.port;
}

void Server::serve() {
  Impl& m = *impl_;
  m.reaper = std::thread([&m] {
    std::unique_lock lock(m.reaper_mutex);
    while (!m.reaper_wake.wait_for(lock, std::chrono::seconds(5), [&] { return m.stopping; })) m.sessions.expire();
  });
  m.http.listen_after_bind();
}

void Server::stop() {
  Impl& m = *impl_;
  {
    std::lock_guard lock(m.reaper_mutex);
    m.stopping = true;
  }
  m.reaper_wake.notify_all();
  m.sessions.close_all();  // a running full-image search stops at its next row
  m.http.stop();
}

}  // namespace ss::studio
