// POST /v1/render, GET /v1/render?scene= and POST /v1/intersect: validate on the HTTP
// thread, run on the render thread through the bounded queue, answer with the image / JSON
// and where the time went. A render has a strong ETag (the same request gives the same
// bytes on the same build and GL renderer), so a GET can be cached and revalidated (304).
#include <charconv>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "renderer/core/error.h"
#include "renderer/gl/driver.h"
#include "renderer/api/render_api.h"
#include "renderer/scene/scene_json.h"
#include "server/accept.h"
#include "server/base64url.h"
#include "server/conditional.h"
#include "server/connection_watch.h"
#include "server/routes.h"

namespace tpps::server {

using nlohmann::json;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A body is JSON when it says so (application/json or any +json type) or says nothing.
void require_json(const httplib::Request& req) {
  if (!req.has_header("Content-Type")) return;
  std::string type = lower(req.get_header_value("Content-Type"));
  type = type.substr(0, type.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  const bool plus_json = type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0;
  if (type == "application/json" || plus_json) return;
  throw HttpError{415, "unsupported_media_type",
                  "expected Content-Type: application/json, got '" + req.get_header_value("Content-Type") + "'",
                  "Content-Type"};
}

// One deadline field: a positive decimal number of milliseconds, 1 to 18 digits without a
// leading zero (the OpenAPI document's pattern).
long long parse_deadline(const std::string& text, const char* where) {
  long long ms = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), ms);
  if (text.empty() || text.size() > 18 || text[0] == '0' || ec != std::errc() || end != text.data() + text.size() ||
      ms <= 0)
    throw HttpError{400, "invalid_header", "expected a positive number of milliseconds, got '" + text + "'", where};
  return ms;
}

// The render's deadline: X-Deadline-Ms (or ?deadline_ms=), capped by --max-deadline-ms.
// Both are checked when both are sent (the header wins): a bad value is never ignored.
int deadline_ms(const Service& s, const httplib::Request& req) {
  long long ms = s.options.deadline_ms;
  if (req.has_param("deadline_ms")) ms = parse_deadline(req.get_param_value("deadline_ms"), "deadline_ms");
  if (req.has_header("X-Deadline-Ms")) ms = parse_deadline(req.get_header_value("X-Deadline-Ms"), "X-Deadline-Ms");
  return static_cast<int>(std::min<long long>(ms, s.options.max_deadline_ms));
}

// The body as JSON. nlohmann reports a number beyond double range ("1e400") as
// out_of_range rather than parse_error, which parse_json_text does not catch: map it here.
json parse_body(const httplib::Request& req) {
  try {
    return parse_json_text(req.body);
  } catch (const json::out_of_range& e) {
    throw UserError("", std::string("invalid JSON: ") + e.what(), "invalid_json");
  }
}

HttpError not_ready(const Service& s) {
  return {503, "not_ready",
          s.state() == DeviceState::Starting ? "the GL context is starting" : "no GL context: " + s.device_error(), "",
          1};
}

// A GL context lost mid-job: the render thread rebuilds it, a retry should succeed.
HttpError context_lost(const ContextLost& e) {
  return {503, "gpu_context_lost",
          std::string("the GL context failed during this job and is being rebuilt; retry (") + e.what() + ")", "", 1};
}

// A stopped job as the HTTP answer: 504 past its deadline, 499 when the client left, 503
// while shutting down. Counts the rejection.
[[noreturn]] void stopped(Service& s, const Job& job, bool deadline, int budget_ms) {
  if (deadline) {
    s.metrics.count_rejected("deadline");
    throw HttpError{504, "deadline_exceeded",
                    "the job passed its deadline of " + std::to_string(budget_ms) +
                        " ms (X-Deadline-Ms, at most --max-deadline-ms)", ""};
  }
  if (job.cancel.load()) {
    s.metrics.count_rejected("cancelled");
    throw HttpError{499, "client_closed_request", "the client closed the connection; the job was cancelled", ""};
  }
  throw HttpError{503, "shutting_down", "the service is shutting down", "", 1};
}

// The deadline of `job` from the request (X-Deadline-Ms or the default); returns the budget.
int set_deadline(const Service& s, const httplib::Request& req, Job& job) {
  const int budget_ms = deadline_ms(s, req);
  job.deadline = Clock::now() + std::chrono::milliseconds(budget_ms);
  return budget_ms;
}

// Queues `job` (its deadline set) and waits for it, cancelling it when the client hangs up.
// Throws HttpError for a full queue (503), a passed deadline (504) or a cancelled / dropped job.
void run_job(Service& s, const httplib::Request& req, const std::shared_ptr<Job>& job, int budget_ms) {
  if (!s.device()) throw not_ready(s);
  if (!s.queue.try_submit(job)) {
    s.metrics.count_rejected("queue_full");
    throw HttpError{503, "queue_full",
                    "the render queue is full (" + std::to_string(s.queue.capacity()) + " waiting); retry later", "", 1};
  }
  std::optional<ConnectionWatch> watch;  // found lazily: most jobs finish before the first poll
  while (!job->wait_for(std::chrono::milliseconds(20))) {
    if (job->cancel.load()) continue;
    if (!watch) watch.emplace(req.local_addr, req.local_port, req.remote_addr, req.remote_port);
    if (watch->closed()) job->cancel = true;
  }
  if (!job->error) return;
  try {
    std::rethrow_exception(job->error);
  } catch (const gl::DrawCancelled& e) {
    stopped(s, *job, e.deadline(), budget_ms);
  } catch (const ContextLost& e) {
    s.metrics.count_rejected("gpu_context_lost");
    throw context_lost(e);
  }
}

// The image types a render answers with, in the server's order of preference.
const std::vector<std::string>& image_types() {
  static const std::vector<std::string> types = {"image/png", "image/x-exr"};
  return types;
}

HttpError not_acceptable(const httplib::Request& req, const std::string& why) {
  HttpError e{406, "not_acceptable", why + " (Accept: " + req.get_header_value("Accept") + ")", "Accept"};
  e.available = image_types();
  return e;
}

// Content negotiation: image.format from Accept when the body names none; when it names
// one, that type must be acceptable. The refusal (406) is returned, not thrown, so that a
// scene with problems of its own is answered 400 first.
std::optional<HttpError> negotiate_format(json& request, const httplib::Request& req) {
  std::optional<std::string> accept;
  if (req.has_header("Accept")) accept = req.get_header_value("Accept");
  if (!request.is_object()) return std::nullopt;  // parse_scene names the problem
  auto image = request.find("image");
  if (image != request.end() && !image->is_object()) return std::nullopt;
  if (image != request.end() && image->contains("format")) {
    const json& format = (*image)["format"];
    if (!accept || !format.is_string() || (format != "png" && format != "exr")) return std::nullopt;
    const std::string type = format == "png" ? "image/png" : "image/x-exr";
    const std::vector<MediaRange> ranges = parse_accept(*accept);
    if (ranges.empty() || quality(ranges, type) > 0) return std::nullopt;
    return not_acceptable(req, "image.format asks for " + type + ", which the request does not accept");
  }
  const std::optional<std::string> chosen = negotiate(accept, image_types());
  if (!chosen) return not_acceptable(req, "a render answers image/png or image/x-exr; the request accepts neither");
  request["image"]["format"] = *chosen == "image/png" ? "png" : "exr";
  return std::nullopt;
}

// What the answer's bytes depend on: the canonical request (its format named; nlohmann
// objects are std::map, so key order and spacing do not matter) and who renders it.
std::string etag_for(const Service& s, const json& canonical) {
  const RenderDevice* d = s.device();
  return strong_etag(std::string(TPPS_VERSION) + "\n" + (d ? d->renderer() + "\n" + d->gl_version() : "") + "\n" +
                     canonical.dump(-1, ' ', false, json::error_handler_t::replace));
}

// A GET render: fresh for a day in any cache. The URL fixes the answer for one build and
// GL renderer; a new build changes the ETag, and the day bounds how long a cache keeps an
// older build's image before it revalidates (a 304 costs no render).
constexpr const char* kGetCacheControl = "public, max-age=86400";

std::string ms(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

namespace handlers {

namespace {
// The render, from the request JSON of either form (a POST body or GET's ?scene=).
void render_json(Service& s, const httplib::Request& req, httplib::Response& res, json request, bool get) {
  if (!res.has_header("Vary")) res.set_header("Vary", "Accept");  // the format may follow Accept
  const std::optional<HttpError> refusal = negotiate_format(request, req);
  auto scene = std::make_shared<Scene>(parse_scene(request));
  if (refusal) throw *refusal;
  const long long pixels = static_cast<long long>(scene->image.width) * scene->image.height;
  if (pixels > s.options.max_pixels)
    throw HttpError{422, "image_too_large",
                    std::to_string(scene->image.width) + "x" + std::to_string(scene->image.height) + " = " +
                        std::to_string(pixels) + " pixels exceeds this server's limit of " +
                        std::to_string(s.options.max_pixels) + " (--max-pixels)",
                    "image"};
  if (!s.device()) throw not_ready(s);
  const std::string etag = etag_for(s, request);
  res.set_header("ETag", etag);
  if (get) res.set_header("Cache-Control", kGetCacheControl);
  // RFC 9110 §13.1.2: a matching If-None-Match is 304 for GET and HEAD, 412 otherwise.
  if (req.has_header("If-None-Match") && if_none_match(req.get_header_value("If-None-Match"), etag)) {
    if (get) {
      res.status = 304;
      return;
    }
    throw HttpError{412, "precondition_failed",
                    "If-None-Match matches this render's ETag " + etag +
                        ": a POST with a matching If-None-Match is not performed (use GET /v1/render?scene= to "
                        "revalidate a cached image)",
                    "If-None-Match"};
  }
  // Planning and encoding run here, on this HTTP worker; the render queue only draws and
  // reads back, so the next job draws while this one is encoded.
  const auto start = Clock::now();
  auto job = std::make_shared<Job>();
  const int budget_ms = set_deadline(s, req, *job);
  auto prepared = std::make_shared<PreparedFrame>();
  try {
    *prepared = prepare_render(*scene, {&job->cancel, job->deadline});
  } catch (const gl::DrawCancelled& e) {
    stopped(s, *job, e.deadline(), budget_ms);
  }
  auto drawn = std::make_shared<RenderedFrame>();
  job->work = [prepared, drawn](RenderDevice& device, const gl::StopToken& stop) {
    *drawn = draw_frame(device, std::move(*prepared), stop);
  };
  run_job(s, req, job, budget_ms);
  if (job->cancel.load()) stopped(s, *job, false, budget_ms);
  if (Clock::now() > job->deadline) stopped(s, *job, true, budget_ms);
  auto out = std::make_shared<RenderOutput>(encode_rendered(std::move(*drawn), scene->image));
  out->total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  // A long encode: a client that left meanwhile gets no image (and counts as cancelled).
  if (out->encode_ms > 20 && ConnectionWatch(req.local_addr, req.local_port, req.remote_addr, req.remote_port).closed()) {
    job->cancel = true;
    stopped(s, *job, false, budget_ms);
  }

  const DrawStats& st = out->stats;
  StageTimes t{job->queue_wait_ms() / 1e3, st.compile_ms / 1e3, st.render_ms / 1e3, st.readback_ms / 1e3,
               out->encode_ms / 1e3};
  s.metrics.count_render("render", to_string(out->method), t, st.cache_hit);
  res.set_header("X-Queue-Ms", ms(job->queue_wait_ms()));
  res.set_header("X-Compile-Ms", ms(st.compile_ms));
  res.set_header("X-Render-Ms", ms(st.render_ms));
  res.set_header("X-Readback-Ms", ms(st.readback_ms));
  res.set_header("X-Encode-Ms", ms(out->encode_ms));
  res.set_header("X-Plan-Ms", ms(out->plan_ms));
  res.set_header("X-Total-Ms", ms(out->total_ms));
  res.set_header("X-Renderer", st.renderer);
  res.set_header("X-Backend", st.backend);
  res.set_header("X-Method", to_string(out->method));
  std::string solid_methods;  // what traced each solid, in order (auto may choose per solid)
  for (Method m : out->solid_methods) solid_methods += (solid_methods.empty() ? "" : ", ") + to_string(m);
  if (!solid_methods.empty()) res.set_header("X-Solid-Methods", solid_methods);
  res.set_header("X-Program-Cache", st.cache_hit ? "hit" : "miss");
  if (!st.program_source.empty()) res.set_header("X-Program-Source", st.program_source);  // memory, disk, compiled
  res.set_content(reinterpret_cast<const char*>(out->bytes.data()), out->bytes.size(), out->content_type.c_str());
}
}  // namespace

void render(Service& s, const httplib::Request& req, httplib::Response& res) {
  require_json(req);
  render_json(s, req, res, parse_body(req), false);
}

void render_get(Service& s, const httplib::Request& req, httplib::Response& res) {
  res.set_header("Vary", "Accept");
  if (!req.has_param("scene"))
    throw HttpError{400, "missing_parameter", "GET /v1/render needs ?scene=<the scene JSON, base64url-encoded>", "scene"};
  const std::string text = req.get_param_value("scene");
  if (text.size() > kMaxSceneParameter)
    throw HttpError{414, "uri_too_long",
                    "?scene= holds " + std::to_string(text.size()) + " characters, more than " +
                        std::to_string(kMaxSceneParameter) + "; POST /v1/render takes larger scenes",
                    "scene"};
  const std::optional<std::string> decoded = base64url_decode(text);
  if (!decoded)
    throw HttpError{400, "invalid_parameter",
                    "?scene= is not base64url (RFC 4648 section 5: A-Z a-z 0-9 - _, '=' padding optional)", "scene"};
  json request;
  try {
    request = parse_json_text(*decoded);
  } catch (const json::out_of_range& e) {
    throw UserError("", std::string("invalid JSON: ") + e.what(), "invalid_json");
  }
  render_json(s, req, res, std::move(request), true);
}

void intersect(Service& s, const httplib::Request& req, httplib::Response& res) {
  require_json(req);
  auto request = std::make_shared<IntersectRequest>(parse_intersect_request(parse_body(req)));
  if (static_cast<long long>(request->segments.size()) > s.options.max_pixels)
    throw HttpError{422, "too_many_segments",
                    std::to_string(request->segments.size()) + " segments exceed this server's limit of " +
                        std::to_string(s.options.max_pixels) + " (--max-pixels)",
                    "segments"};
  auto answer = std::make_shared<json>();
  auto job = std::make_shared<Job>();
  const int budget_ms = set_deadline(s, req, *job);
  auto work_ms = std::make_shared<double>(0.0);
  job->work = [request, answer, work_ms](RenderDevice& device, const gl::StopToken& stop) {
    const auto start = Clock::now();
    *answer = intersect_segments(device, *request, stop);
    *work_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  };
  run_job(s, req, job, budget_ms);
  s.metrics.count_render("intersect", answer->value("method", std::string("unknown")),
                        {job->queue_wait_ms() / 1e3, 0, *work_ms / 1e3, 0, 0}, std::nullopt);
  res.set_header("X-Queue-Ms", ms(job->queue_wait_ms()));
  res.set_header("X-Render-Ms", ms(*work_ms));
  res.set_header("X-Renderer", answer->value("renderer", ""));
  res.set_content(answer->dump(), "application/json");
}

}  // namespace handlers
}  // namespace tpps::server
