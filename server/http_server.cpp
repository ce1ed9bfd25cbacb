#include "server/http_server.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "renderer/core/error.h"
#include "server/elastic_pool.h"
#include "server/routes.h"

namespace tpps::server {

namespace {
// When the current request's headers arrived (set before routing; 0 for requests httplib
// answers itself before routing, e.g. a 413 from Content-Length).
thread_local Clock::time_point t_request_start{};

std::mutex log_mutex;

std::string utc_now() {
  char buf[32];
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Status codes httplib produces itself (unknown path, body too large, unparsable request).
HttpError library_error(const ServerOptions& o, int status) {
  switch (status) {
    case 404: return {404, "not_found", "no such endpoint (see GET / and api.md)", ""};
    case 413: return {413, "payload_too_large", "request body exceeds " + std::to_string(o.max_body) + " bytes (--max-body)", ""};
    case 414:
      return {414, "uri_too_long",
              "request URI over 8192 bytes (GET /v1/render?scene= takes at most " + std::to_string(kMaxSceneParameter) +
                  " characters; POST larger scenes)",
              ""};
    case 400: return {400, "bad_request", "malformed HTTP request", ""};
    default: return {status, "http_" + std::to_string(status), "HTTP error " + std::to_string(status), ""};
  }
}
}  // namespace

namespace {
// The Access-Control-Allow-Origin for this request: its Origin when --cors-origin lists it,
// "*" when the list holds "*", else "" (no CORS headers: the browser refuses the answer).
std::string cors_origin_for(const httplib::Request& req, const ServerOptions& o) {
  if (o.cors_origins.empty() || !req.has_header("Origin")) return "";
  const std::string origin = req.get_header_value("Origin");
  for (const std::string& allowed : o.cors_origins) {
    if (allowed == "*") return "*";
    if (allowed == origin) return origin;
  }
  return "";
}

void add_cors_headers(const httplib::Request& req, httplib::Response& res, const ServerOptions& o) {
  if (o.cors_origins.empty()) return;
  // One Vary field (httplib's set_header adds another line): "Accept, Origin" on renders.
  const std::string vary = res.has_header("Vary") ? res.get_header_value("Vary") + ", Origin" : "Origin";
  res.headers.erase("Vary");
  res.set_header("Vary", vary);
  const std::string allow = cors_origin_for(req, o);
  if (allow.empty()) return;
  res.set_header("Access-Control-Allow-Origin", allow);
  res.set_header("Access-Control-Expose-Headers",
                 "ETag, Retry-After, X-Request-Id, X-Queue-Ms, X-Compile-Ms, X-Render-Ms, X-Readback-Ms, X-Encode-Ms, "
                 "X-Method, X-Solid-Methods, X-Program-Cache, X-Renderer, X-Backend");
}

ConnectionLimits limits_for(const ServerOptions& o) {
  ConnectionLimits l = o.limits;
  l.max_wire_body = 2 * o.max_body + 64 * 1024;  // chunk framing may double a body, not more
  return l;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// RFC 9112 message framing, checked before any body byte is read: one Content-Length of
// digits, or Transfer-Encoding: chunked alone, never both (a proxy in front may frame the
// request differently: request smuggling); a POST says how long its body is.
std::optional<HttpError> framing_error(const httplib::Request& req, const ServerOptions& o) {
  const std::size_t lengths = req.get_header_value_count("Content-Length");
  const std::size_t codings = req.get_header_value_count("Transfer-Encoding");
  if (lengths > 1) return HttpError{400, "bad_framing", "more than one Content-Length header", "Content-Length"};
  if (codings > 1) return HttpError{400, "bad_framing", "more than one Transfer-Encoding header", "Transfer-Encoding"};
  if (lengths && codings)
    return HttpError{400, "bad_framing", "both Content-Length and Transfer-Encoding (RFC 9112, section 6.1)", "Transfer-Encoding"};
  if (codings) {
    const std::string coding = trimmed(req.get_header_value("Transfer-Encoding"));
    if (lower(coding) != "chunked")
      return HttpError{501, "unsupported_transfer_encoding",
                       "Transfer-Encoding '" + coding + "' is not supported (only 'chunked'; compress with Content-Encoding)",
                       "Transfer-Encoding"};
    if (req.version == "HTTP/1.0") return HttpError{400, "bad_framing", "HTTP/1.0 has no chunked transfer coding", "Transfer-Encoding"};
  }
  if (lengths) {
    const std::string length = trimmed(req.get_header_value("Content-Length"));
    if (length.empty() || length.find_first_not_of("0123456789") != std::string::npos)
      return HttpError{400, "bad_framing", "Content-Length must be a decimal number of bytes, got '" + length + "'",
                       "Content-Length"};
    if (length.size() > 19 || std::stoull(length) > o.max_body) return library_error(o, 413);
  }
  if (req.method == "POST" && !lengths && !codings)
    return HttpError{411, "length_required", "a POST needs Content-Length or Transfer-Encoding: chunked", "Content-Length"};
  return std::nullopt;
}

// A body on a request whose route reads none is never read: close after the answer so
// its bytes are not parsed as the next request.
bool unread_body(const httplib::Request& req) {
  if (req.method == "POST") return false;
  if (req.has_header("Transfer-Encoding")) return true;
  const std::string length = trimmed(req.get_header_value("Content-Length"));
  return !length.empty() && length.find_first_not_of('0') != std::string::npos;
}

// Reads the body through httplib's content reader (after Content-Encoding is undone and
// chunks are joined), stopping at --max-body of decoded bytes: a small gzip body can
// inflate to gigabytes, a chunked one announces no length.
std::optional<HttpError> read_body(const httplib::ContentReader& reader, httplib::Response& res,
                                   const ServerOptions& o, std::string& body) {
  bool too_large = false;
  const bool ok = reader([&](const char* data, std::size_t n) {
    if (body.size() + n > o.max_body) return !(too_large = true);
    body.append(data, n);
    return true;
  });
  if (too_large)
    return HttpError{413, "payload_too_large",
                     "request body exceeds " + std::to_string(o.max_body) + " bytes once decoded (--max-body)", ""};
  if (ok) return std::nullopt;
  if (res.status == 415)
    return HttpError{415, "unsupported_media_type", "unsupported Content-Encoding (gzip and deflate are)", "Content-Encoding"};
  return HttpError{400, "bad_request", "the request body could not be read (truncated, or its Content-Encoding does not decode)", ""};
}
}  // namespace

HttpServer::HttpServer(ServerOptions options)
    : service_(std::make_unique<Service>(std::move(options))),
      http_(limits_for(service_->options), service_->options.connections_per_client) {
  const ServerOptions& o = service_->options;
  const std::size_t threads = static_cast<std::size_t>(std::max(2, o.threads));
  http_.new_task_queue = [threads] { return new ElasticPool(threads); };
  http_.set_payload_max_length(o.max_body);
  http_.set_keep_alive_max_count(1000);
  http_.set_tcp_nodelay(true);
  http_.on_violation = [this](const Violation& v, const std::string& remote) { log_violation(v, remote); };
  install_routes();
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::install_routes() {
  Service* s = service_.get();
  const ServerOptions* o = &s->options;
  for (const Route& route : routes()) {
    if (std::string(route.method) == "POST") {
      http_.Post(route.path, [s, o, &route](const httplib::Request& req, httplib::Response& res,
                                            const httplib::ContentReader& reader) {
        httplib::Request whole = req;
        if (auto error = read_body(reader, res, *o, whole.body)) {
          res.set_header("Connection", "close");  // the rest of the body is never read
          send_error(res, *error);
          return;
        }
        run_route(route, *s, whole, res);
      });
    } else {
      http_.Get(route.path, [s, &route](const httplib::Request& req, httplib::Response& res) { run_route(route, *s, req, res); });
    }
  }
  http_.set_pre_routing_handler([o](const httplib::Request& req, httplib::Response& res) {
    t_request_start = Clock::now();
    last_error_code().clear();
    current_request_id() = request_id_for(req);
    // Framing is checked now, before httplib reads a body (an announced body over
    // --max-body would be read and discarded first, until the read timeout for a client
    // that never sends it). The connection closes after the answer, so an unread body is
    // never taken for the next request.
    if (auto error = framing_error(req, *o)) {
      res.set_header("Connection", "close");
      send_error(res, *error);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (unread_body(req)) res.set_header("Connection", "close");
    // A method the path does not take (PUT, DELETE, PATCH, TRACE, a GET on a POST-only
    // route, ...): 405 with Allow (RFC 9110 section 15.5.6), before any body is read.
    const std::string allow = allowed_methods(req.path);
    if (!allow.empty() && req.method != "OPTIONS" && (", " + allow + ",").find(", " + req.method + ",") == std::string::npos) {
      res.set_header("Allow", allow);
      res.set_header("Connection", "close");  // a body, if any, is never read
      send_error(res, {405, "method_not_allowed", req.method + " is not allowed here (Allow: " + allow + ")", ""});
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http_.set_error_handler(httplib::Server::HandlerWithResponse(
      [o](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;  // ours already
        send_error(res, library_error(*o, res.status));
        return httplib::Server::HandlerResponse::Handled;
      }));
  http_.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
    std::string what = "unknown exception";
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
    send_error(res, {500, "internal_error", what, ""});
  });
  // Counted and logged just before the response is written (post-routing runs for every
  // response, httplib's own errors included), so a client that reads /metrics right after
  // an answer sees that answer counted. An answer to a broken connection limit is the
  // guard's (log_violation), not httplib's.
  http_.set_post_routing_handler([this, o](const httplib::Request& req, httplib::Response& res) {
    GuardedStream* stream = GuardedServer::current();
    if (stream && stream->violation()) return;
    if (stream && res.get_header_value("Connection") == "close") stream->close_after_response();
    if (current_request_id().empty()) current_request_id() = request_id_for(req);  // httplib's own answers
    res.set_header("X-Request-Id", current_request_id());
    add_cors_headers(req, res, *o);
    log_request(req, res);
  });
  // Preflight (and plain OPTIONS): what may be sent from where.
  http_.Options(".*", [o](const httplib::Request& req, httplib::Response& res) {
    res.status = 204;
    const std::string allow = allowed_methods(req.path);
    res.set_header("Allow", allow.empty() ? "GET, HEAD, POST, OPTIONS" : allow);
    if (cors_origin_for(req, *o).empty()) return;
    res.set_header("Access-Control-Allow-Methods", "GET, POST, OPTIONS");
    res.set_header("Access-Control-Allow-Headers",
                   "Content-Type, Content-Encoding, Accept, If-None-Match, X-Deadline-Ms, X-Request-Id");
    res.set_header("Access-Control-Max-Age", "600");
  });
}

void HttpServer::log_violation(const Violation& v, const std::string& remote) {
  service_->metrics.count_request("other", v.status, 0.0);
  service_->metrics.count_rejected(v.code);
  const std::string id = std::exchange(current_request_id(), {});
  if (!service_->options.log) return;
  nlohmann::json line = {{"ts", utc_now()}, {"route", "other"}, {"status", v.status}, {"error", v.code},
                         {"message", v.message}, {"remote", remote}, {"request_id", id}};
  std::lock_guard lock(log_mutex);  // and the line in one write, as log_message
  *service_->options.log << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" << std::flush;
}

void HttpServer::log_request(const httplib::Request& req, const httplib::Response& res) {
  double seconds = 0.0;
  if (t_request_start != Clock::time_point{})
    seconds = std::chrono::duration<double>(Clock::now() - t_request_start).count();
  t_request_start = {};
  const std::string route = route_name(req.method, req.path);
  service_->metrics.count_request(route, res.status, seconds);
  if (!service_->options.log) return;
  nlohmann::json line = {{"ts", utc_now()},     {"method", req.method},       {"path", req.path},
                         {"route", route},      {"status", res.status},       {"ms", std::round(seconds * 1e6) / 1e3},
                         {"bytes", res.body.size()}, {"remote", req.remote_addr},
                         {"request_id", std::exchange(current_request_id(), {})}};
  // Behind the shipped nginx every remote is nginx: keep who it forwarded for (as sent, cut
  // at 256 bytes; it is the client's claim, not a verified address).
  if (req.has_header("X-Forwarded-For")) line["forwarded_for"] = req.get_header_value("X-Forwarded-For").substr(0, 256);
  if (res.has_header("X-Program-Cache")) line["cache_hit"] = res.get_header_value("X-Program-Cache") == "hit";
  if (res.has_header("X-Queue-Ms")) line["queue_ms"] = std::stod(res.get_header_value("X-Queue-Ms"));
  if (res.has_header("X-Render-Ms")) line["render_ms"] = std::stod(res.get_header_value("X-Render-Ms"));
  if (!last_error_code().empty()) line["error"] = last_error_code();
  last_error_code().clear();
  std::lock_guard lock(log_mutex);  // and the line in one write, as log_message
  *service_->options.log << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" << std::flush;
}

void HttpServer::log_message(const std::string& text) {
  if (!service_->options.log) return;
  std::lock_guard lock(log_mutex);
  *service_->options.log << text + "\n" << std::flush;
}

int HttpServer::bind() {
  const ServerOptions& o = service_->options;
  if (o.port == 0) port_ = http_.bind_to_any_port(o.host);
  else port_ = http_.bind_to_port(o.host, o.port) ? o.port : -1;
  if (port_ <= 0)
    throw InternalError("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                        " (address in use or not local?); choose another with --host/--port (0 = any free port)");
  return port_;
}

void HttpServer::start() {
  if (port_ <= 0) bind();
  device_starter_ = std::thread([this] { service_->start_device(); });
  listener_ = std::thread([this] { http_.listen_after_bind(); });
}

bool HttpServer::wait_ready(std::chrono::milliseconds timeout) const {
  const auto until = Clock::now() + timeout;
  while (service_->state() == DeviceState::Starting && Clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return service_->state() == DeviceState::Ready;
}

void HttpServer::stop() {
  std::lock_guard lock(stop_mutex_);
  if (stopped_) return;
  stopped_ = true;
  // httplib 0.11 has no wait_until_ready: a stop() that races listen_after_bind() must wait
  // until the loop runs, or the loop would start after the stop and never end.
  if (listener_.joinable()) {
    for (int i = 0; i < 2000 && !http_.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    http_.stop();      // closes the listening socket; in-flight handlers run to the end
    listener_.join();  // returns once the worker pool has drained
  }
  if (device_starter_.joinable()) device_starter_.join();
  service_->stop_device();  // queued jobs are done by now; release the context
}

}  // namespace tpps::server
