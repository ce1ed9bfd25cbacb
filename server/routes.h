#pragma once
// The HTTP routes, as one table of plain functions (registered in http_server.cpp).
// A handler reads the request, calls the core and fills the response; a problem is thrown
// (HttpError, tpps::UserError) and turned into the error JSON by the caller.
#include <string>
#include <string_view>
#include <vector>

#include <httplib.h>

#include "server/service.h"

namespace tpps::server {

using Handler = void (*)(Service& service, const httplib::Request& req, httplib::Response& res);

struct Route {
  const char* method;  // "GET" | "POST"
  const char* path;    // exact path, or a regex for httplib when it contains '('
  const char* name;    // the metrics / log label
  Handler handler;
};

/// Every route of the service.
const std::vector<Route>& routes();

/// The route label for a request path ("other" when none matches).
std::string route_name(const std::string& method, const std::string& path);

/// Writes {"error": {"code", "message", "path"}} with `status`.
void send_error(httplib::Response& res, const HttpError& error);

/// Runs `route.handler`, mapping HttpError, UserError (400, or 422 for kind
/// "not_renderable") and anything else (500) to the error JSON.
void run_route(const Route& route, Service& service, const httplib::Request& req, httplib::Response& res);

/// The error code of the last response written on this thread (for the log line).
std::string& last_error_code();

}  // namespace tpps::server

namespace tpps::server::handlers {
// routes_render.cpp
void render(Service& service, const httplib::Request& req, httplib::Response& res);
void intersect(Service& service, const httplib::Request& req, httplib::Response& res);
// routes.cpp
void presets(Service& service, const httplib::Request& req, httplib::Response& res);
void healthz(Service& service, const httplib::Request& req, httplib::Response& res);
void metrics(Service& service, const httplib::Request& req, httplib::Response& res);
void viewer_index(Service& service, const httplib::Request& req, httplib::Response& res);
void viewer_asset(Service& service, const httplib::Request& req, httplib::Response& res);
}  // namespace tpps::server::handlers
