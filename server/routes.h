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

/// The longest ?scene= of GET /v1/render (base64url characters; about 4.5 KiB of JSON):
/// the request line stays under httplib's 8 KiB URI limit, so the answer names the field.
inline constexpr std::size_t kMaxSceneParameter = 6144;

/// Every route of the service.
const std::vector<Route>& routes();

/// The Allow value of a path: its routes' methods, with HEAD beside GET and OPTIONS
/// ("GET, HEAD, POST, OPTIONS"); "" for a path no route serves.
std::string allowed_methods(const std::string& path);

/// The route label for a request path ("other" when none matches).
std::string route_name(const std::string& method, const std::string& path);

/// Writes an RFC 9457 problem (application/problem+json): type, title, status, detail,
/// code, path, pointer (for body fields), request_id, and the same facts as the original
/// {"error": {"code", "message", "path"}} member, which clients of the first API read.
void send_error(httplib::Response& res, const HttpError& error);

/// The reason phrase of a status ("Content Too Large"), the problem's title.
const char* status_title(int status);

/// "solids[0].points.D" -> "/solids/0/points/D" (RFC 6901).
std::string json_pointer(const std::string& path);

/// The X-Request-Id of the request this thread answers: the client's when it is 1-128
/// characters of [A-Za-z0-9._:-], else a new random one. Set before routing.
std::string& current_request_id();
/// A request id for `req` (its X-Request-Id if acceptable, else 16 random hex digits).
std::string request_id_for(const httplib::Request& req);

/// Runs `route.handler`, mapping HttpError, UserError (400, or 422 for kind
/// "not_renderable") and anything else (500) to the error JSON.
void run_route(const Route& route, Service& service, const httplib::Request& req, httplib::Response& res);

/// The error code of the last response written on this thread (for the log line).
std::string& last_error_code();

}  // namespace tpps::server

namespace tpps::server::handlers {
// routes_render.cpp
void render(Service& service, const httplib::Request& req, httplib::Response& res);
void render_get(Service& service, const httplib::Request& req, httplib::Response& res);
void intersect(Service& service, const httplib::Request& req, httplib::Response& res);
// routes_mesh.cpp
void mesh(Service& service, const httplib::Request& req, httplib::Response& res);
// routes.cpp
void openapi(Service& service, const httplib::Request& req, httplib::Response& res);
void presets(Service& service, const httplib::Request& req, httplib::Response& res);
void healthz(Service& service, const httplib::Request& req, httplib::Response& res);
void livez(Service& service, const httplib::Request& req, httplib::Response& res);
void readyz(Service& service, const httplib::Request& req, httplib::Response& res);
void metrics(Service& service, const httplib::Request& req, httplib::Response& res);
void viewer_index(Service& service, const httplib::Request& req, httplib::Response& res);
void viewer_asset(Service& service, const httplib::Request& req, httplib::Response& res);
}  // namespace tpps::server::handlers
