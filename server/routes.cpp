#include "server/routes.h"

#include <cstdio>
#include <random>
#include <regex>

#include <nlohmann/json.hpp>

#include "renderer/core/error.h"
#include "renderer/scene/methods.h"
#include "renderer/scene/presets.h"
#include "server/process_metrics.h"
#include "server/viewer_assets.h"

namespace tpps::server {

using nlohmann::json;

const std::vector<Route>& routes() {
  static const std::vector<Route> table = {
      {"POST", "/v1/render", "render", handlers::render},
      {"GET", "/v1/render", "render", handlers::render_get},
      {"POST", "/v1/intersect", "intersect", handlers::intersect},
      {"POST", "/v1/mesh", "mesh", handlers::mesh},
      {"GET", "/v1/presets", "presets", handlers::presets},
      {"GET", "/v1/openapi.json", "openapi", handlers::openapi},
      {"GET", "/healthz", "healthz", handlers::healthz},
      {"GET", "/livez", "livez", handlers::livez},
      {"GET", "/readyz", "readyz", handlers::readyz},
      {"GET", "/metrics", "metrics", handlers::metrics},
      {"GET", "/", "viewer", handlers::viewer_index},
      {"GET", R"(/viewer/([A-Za-z0-9_.-]+))", "viewer", handlers::viewer_asset},
  };
  return table;
}

namespace {
const std::vector<std::regex>& route_patterns() {
  static const std::vector<std::regex> patterns = [] {
    std::vector<std::regex> r;
    for (const Route& route : routes()) r.emplace_back(route.path);
    return r;
  }();
  return patterns;
}
}  // namespace

std::string allowed_methods(const std::string& path) {
  bool get = false, post = false;
  for (std::size_t i = 0; i < routes().size(); ++i) {
    if (!std::regex_match(path, route_patterns()[i])) continue;
    (std::string(routes()[i].method) == "GET" ? get : post) = true;
  }
  if (!get && !post) return "";
  return std::string(get ? "GET, HEAD, " : "") + (post ? "POST, " : "") + "OPTIONS";
}

std::string route_name(const std::string& method, const std::string& path) {
  for (std::size_t i = 0; i < routes().size(); ++i)
    if (std::regex_match(path, route_patterns()[i])) return routes()[i].name;
  (void)method;
  return "other";
}

std::string& last_error_code() {
  thread_local std::string code;
  return code;
}

const char* status_title(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 406: return "Not Acceptable";
    case 408: return "Request Timeout";
    case 411: return "Length Required";
    case 412: return "Precondition Failed";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 431: return "Request Header Fields Too Large";
    case 499: return "Client Closed Request";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return status >= 500 ? "Server Error" : "Client Error";
  }
}

std::string json_pointer(const std::string& path) {
  std::string out;
  std::string token;
  auto flush = [&] {
    out += '/';
    for (char c : token) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    token.clear();
  };
  bool pending = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.' || c == '[') {
      if (pending) flush();
      pending = c == '.';
      if (c == '[') {
        const std::size_t close = path.find(']', i);
        token = path.substr(i + 1, close - i - 1);
        flush();
        i = close == std::string::npos ? path.size() : close;
      }
      continue;
    }
    token += c;
    pending = true;
  }
  if (pending) flush();
  return out;
}

std::string& current_request_id() {
  thread_local std::string id;
  return id;
}

std::string request_id_for(const httplib::Request& req) {
  const std::string given = req.get_header_value("X-Request-Id");
  if (!given.empty() && given.size() <= 128 &&
      given.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._:-") == std::string::npos)
    return given;
  thread_local std::mt19937_64 random{std::random_device{}()};
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(random()));
  return buf;
}

void send_error(httplib::Response& res, const HttpError& e) {
  res.status = e.status;
  if (e.retry_after_s > 0) res.set_header("Retry-After", std::to_string(e.retry_after_s));
  json body = {{"type", "urn:tpps:error:" + e.code},
               {"title", status_title(e.status)},
               {"status", e.status},
               {"detail", e.message},
               {"code", e.code},
               {"path", e.path},
               {"error", {{"code", e.code}, {"message", e.message}, {"path", e.path}}}};
  if (!e.pointer.empty()) body["pointer"] = e.pointer;
  if (!e.available.empty()) body["available"] = e.available;
  if (!current_request_id().empty()) body["request_id"] = current_request_id();
  // Messages may quote client bytes (a header value): never let invalid UTF-8 turn an
  // error answer into an exception.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/problem+json");
  last_error_code() = e.code;
}

void run_route(const Route& route, Service& service, const httplib::Request& req, httplib::Response& res) {
  try {
    route.handler(service, req, res);
  } catch (const HttpError& e) {
    send_error(res, e);
  } catch (const UserError& e) {
    // Schema, JSON and expression errors are the client's (400); a valid request this
    // service cannot render (method not applicable / not built) is 422.
    send_error(res, {e.kind() == "not_renderable" ? 422 : 400, e.kind(), e.message(), e.path(), 0,
                     e.path().empty() ? "" : json_pointer(e.path())});
  } catch (const std::exception& e) {
    send_error(res, {500, "internal_error", e.what(), ""});
  } catch (...) {
    send_error(res, {500, "internal_error", "unknown exception", ""});
  }
}

namespace handlers {

void presets(Service&, const httplib::Request&, httplib::Response& res) {
  json all = json::array();
  for (const Preset& p : tpps::presets()) {
    json weights = json::object();
    for (std::size_t i = 0; i < p.point_names.size(); ++i) weights[p.point_names[i]] = p.weights[i];
    all.push_back({{"name", p.name}, {"points", p.point_names}, {"weights", weights}, {"vertices", p.vertices}});
  }
  json method_list = json::array();
  for (const MethodInfo& m : methods())
    method_list.push_back({{"name", m.name}, {"available", m.available}, {"summary", m.summary}});
  res.set_content(json{{"presets", all}, {"methods", method_list}}.dump(), "application/json");
}

void healthz(Service& s, const httplib::Request&, httplib::Response& res) {
  json body = {{"version", TPPS_VERSION},
               {"queue", {{"waiting", s.metrics.queue_depth.load()}, {"capacity", s.queue.capacity()}}}};
  const DeviceState state = s.state();
  if (RenderDevice* device = s.device()) {
    body["backend"] = device->backend();
    body["renderer"] = device->renderer();
    body["gl_version"] = device->gl_version();
    body["gpu_context_rebuilds"] = device->rebuilds();
    body["gpu_context_renewals"] = device->renewals();
    if (state == DeviceState::Ready) {
      body["status"] = "ok";
      res.set_content(body.dump(), "application/json");
      return;
    }
  }
  // Starting, Broken, or Recovering (a draw failed; the render thread rebuilds its context).
  const char* status = state == DeviceState::Starting ? "starting" : state == DeviceState::Recovering ? "recovering" : "broken";
  const char* code = state == DeviceState::Recovering ? "gpu_context_lost" : "not_ready";
  body["status"] = status;
  body["error"] = {{"code", code},
                   {"message", state == DeviceState::Starting ? "the GL context is starting" : s.device_error()},
                   {"path", ""}};
  res.status = 503;
  res.set_header("Retry-After", "1");
  res.set_content(body.dump(), "application/json");
  last_error_code() = code;
}

void livez(Service&, const httplib::Request&, httplib::Response& res) {
  // The process answers: nothing else is checked (a GL context being rebuilt is /readyz's).
  res.set_content(json{{"status", "alive"}, {"version", TPPS_VERSION}}.dump(), "application/json");
}

void readyz(Service& s, const httplib::Request& req, httplib::Response& res) { healthz(s, req, res); }

void metrics(Service& s, const httplib::Request&, httplib::Response& res) {
  if (RenderDevice* device = s.device()) {
    s.metrics.ready = device->healthy() ? 1 : 0;
    s.metrics.context_rebuilds = device->rebuilds();
    s.metrics.context_renewals = device->renewals();
  }
  std::string text = s.metrics.text();
  text += "# HELP tpps_queue_capacity Jobs that may wait for the render thread (--queue).\n"
          "# TYPE tpps_queue_capacity gauge\ntpps_queue_capacity " + std::to_string(s.queue.capacity()) + "\n";
  text += build_info_metric(s.device() ? s.device()->renderer() : "") + process_metrics();
  res.set_content(text, "text/plain; version=0.0.4; charset=utf-8");
}

namespace {
const char* content_type_for(std::string_view name) {
  auto ends = [&](std::string_view ext) { return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext; };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

void send_asset(const std::string& name, httplib::Response& res) {
  std::string_view data = embedded::viewer(name);
  if (data.empty()) throw HttpError{404, "not_found", "no viewer asset '" + name + "'", ""};
  res.set_header("Cache-Control", "no-cache");
  res.set_content(data.data(), data.size(), content_type_for(name));
}
}  // namespace

void viewer_index(Service&, const httplib::Request&, httplib::Response& res) { send_asset("index.html", res); }

void viewer_asset(Service&, const httplib::Request& req, httplib::Response& res) {
  send_asset(req.matches.size() > 1 ? req.matches[1].str() : "", res);
}

}  // namespace handlers
}  // namespace tpps::server
