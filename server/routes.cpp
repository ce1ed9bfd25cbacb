#include "server/routes.h"

#include <regex>

#include <nlohmann/json.hpp>

#include "renderer/error.h"
#include "renderer/methods.h"
#include "renderer/presets.h"
#include "server/viewer_assets.h"

namespace tpps::server {

using nlohmann::json;

const std::vector<Route>& routes() {
  static const std::vector<Route> table = {
      {"POST", "/v1/render", "render", handlers::render},
      {"POST", "/v1/intersect", "intersect", handlers::intersect},
      {"GET", "/v1/presets", "presets", handlers::presets},
      {"GET", "/healthz", "healthz", handlers::healthz},
      {"GET", "/metrics", "metrics", handlers::metrics},
      {"GET", "/", "viewer", handlers::viewer_index},
      {"GET", R"(/viewer/([A-Za-z0-9_.-]+))", "viewer", handlers::viewer_asset},
  };
  return table;
}

std::string route_name(const std::string& method, const std::string& path) {
  static const std::vector<std::regex> patterns = [] {
    std::vector<std::regex> r;
    for (const Route& route : routes()) r.emplace_back(route.path);
    return r;
  }();
  for (std::size_t i = 0; i < routes().size(); ++i)
    if (std::regex_match(path, patterns[i])) return routes()[i].name;
  (void)method;
  return "other";
}

std::string& last_error_code() {
  thread_local std::string code;
  return code;
}

void send_error(httplib::Response& res, const HttpError& e) {
  res.status = e.status;
  if (e.retry_after_s > 0) res.set_header("Retry-After", std::to_string(e.retry_after_s));
  json body = {{"error", {{"code", e.code}, {"message", e.message}, {"path", e.path}}}};
  // Messages may quote client bytes (a header value): never let invalid UTF-8 turn an
  // error answer into an exception.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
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
    send_error(res, {e.kind() == "not_renderable" ? 422 : 400, e.kind(), e.message(), e.path()});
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

void metrics(Service& s, const httplib::Request&, httplib::Response& res) {
  if (RenderDevice* device = s.device()) {
    s.metrics.ready = device->healthy() ? 1 : 0;
    s.metrics.context_rebuilds = device->rebuilds();
    s.metrics.context_renewals = device->renewals();
  }
  res.set_content(s.metrics.text(), "text/plain; version=0.0.4; charset=utf-8");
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
