#include "server/openapi.h"

#include "renderer/scene/request_fields.h"
#include "server/base64url.h"
#include "server/routes.h"

namespace tpps::server {

using nlohmann::json;

namespace {
json ref(const char* name) { return {{"$ref", std::string("#/components/schemas/") + name}}; }

// An error answer: RFC 9457 problem details.
json problem(const char* description) {
  return {{"description", description}, {"content", {{"application/problem+json", {{"schema", ref("Problem")}}}}}};
}

json json_answer(const char* description, json schema) {
  return {{"description", description}, {"content", {{"application/json", {{"schema", std::move(schema)}}}}}};
}

json binary(std::initializer_list<const char*> types) {
  json content = json::object();
  for (const char* t : types) content[t] = {{"schema", {{"type", "string"}, {"contentMediaType", t}}}};
  return content;
}

json header(const char* description, json schema = {{"type", "string"}}) {
  return {{"description", description}, {"schema", std::move(schema)}};
}

// The answers every route that queues work may give besides its own.
void add_queue_errors(json& responses) {
  responses["499"] = problem("the client closed the connection; the job was cancelled");
  responses["503"] = problem("queue full, GL context starting or lost, or shutting down (Retry-After)");
  responses["504"] = problem("the job passed its deadline (X-Deadline-Ms, at most --max-deadline-ms)");
}

json deadline_parameters() {
  // A header is text: its schema is the digits (a typed header schema would have clients
  // and testers validate "1" as a string against "integer").
  return json::array({{{"name", "X-Deadline-Ms"}, {"in", "header"}, {"required", false},
                       {"description", "the job's deadline in ms, a positive integer (capped by --max-deadline-ms)"},
                       {"schema", {{"type", "string"}, {"pattern", "^[1-9][0-9]{0,17}$"}}}},
                      {{"name", "deadline_ms"}, {"in", "query"}, {"required", false},
                       {"description", "as X-Deadline-Ms, when a header cannot be set"},
                       {"schema", {{"type", "integer"}, {"minimum", 1}, {"maximum", 999999999999999999LL}}}}});
}

json render_responses(bool get) {
  json ok = {{"description", "the image (PNG 8-bit RGBA or EXR float channels)"},
             {"headers",
              {{"ETag", header("strong validator: a hash of the canonical request, its format, the build and the GL renderer")},
               {"Vary", header("Accept (the format may follow it)")},
               {"X-Method", header("the method that drew the image")},
               {"X-Solid-Methods", header("per solid, in order, the method that traced it (auto chooses per solid)")}}},
             {"content", binary({"image/png", "image/x-exr"})}};
  if (get) ok["headers"]["Cache-Control"] = header("public, max-age=86400");
  json r = {{"200", ok},
            {"400", problem("invalid JSON or scene (path and pointer name the field)")},
            {"406", problem("no acceptable format: Accept excludes image/png and image/x-exr (or the one image.format asks for)")},
            {"422", problem("valid, but not renderable here (method not built, image over --max-pixels, ...)")}};
  if (get) {
    r["304"] = {{"description", "Not Modified: If-None-Match matches the ETag"},
                {"headers", {{"ETag", header("the validator")}, {"Cache-Control", header("as the 200")}}}};
    r["414"] = problem("?scene= is too long: POST larger scenes");
  } else {
    r["411"] = problem("no Content-Length or Transfer-Encoding");
    r["412"] = problem("If-None-Match matches: a POST is not performed (RFC 9110 section 13.1.2)");
    r["413"] = problem("body over --max-body");
    r["415"] = problem("the body is not JSON, or its Content-Encoding is not gzip/deflate");
  }
  add_queue_errors(r);
  return r;
}

json json_body(const char* schema, const char* description, json example) {
  return {{"required", true},
          {"description", description},
          {"content", {{"application/json", {{"schema", ref(schema)}, {"example", std::move(example)}}}}}};
}

// Small requests that succeed (the examples a client, and Schemathesis, start from).
json example_scene() {
  return {{"solids", {{{"preset", "tetrahedron"}, {"points", {{"A", {0, 0, 0}}, {"B", {3, 5, 0}}, {"C", {8, 3, 0}}, {"D", {4, 2, 7}}}}}}},
          {"camera", {{"orbit", {{"theta", 2.0}, {"phi", 1.2}, {"radius", 13}}}}},
          {"image", {{"width", 32}, {"height", 24}}}};
}

json example_intersect() {
  return {{"solid",
           {{"points", {{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}, {"D", {0, 0, 1}}}},
            {"weights", {{"B", "u"}, {"C", "v"}, {"D", "w"}}}}},
          {"segments", {{{0.1, 0.1, -1}, {0.1, 0.1, 1}}}}};
}

json post_errors(json r) {
  r["400"] = problem("invalid JSON or request (path and pointer name the field)");
  r["411"] = problem("no Content-Length or Transfer-Encoding");
  r["413"] = problem("body over --max-body");
  r["415"] = problem("the body is not JSON, or its Content-Encoding is not gzip/deflate");
  r["422"] = problem("valid, but not possible here (method not built or not applicable, over a limit)");
  return r;
}

json accept_parameter() {
  return {{"name", "Accept"}, {"in", "header"}, {"required", false},
          {"description", "image/png (the default) or image/x-exr, with q-values; used when image.format is absent"},
          {"schema", {{"type", "string"}}}};
}

json if_none_match_parameter(const char* description) {
  return {{"name", "If-None-Match"}, {"in", "header"}, {"required", false}, {"description", description},
          {"schema", {{"type", "string"}}}};
}

json component_schemas() {
  json schemas = tpps::request_fields::request_schemas("#/components/schemas/");
  const json number = {{"type", "number"}};
  const json vec3 = {{"type", "array"}, {"items", number}, {"minItems", 3}, {"maxItems", 3}};
  const json point = {{"type", "object"}, {"properties", {{"face", {{"type", "string"}}}, {"uvw", vec3}}}};
  schemas["Problem"] = {
      {"type", "object"},
      {"description", "RFC 9457 problem details, with the first API's error member kept"},
      {"required", {"type", "title", "status", "detail", "code", "path", "error"}},
      {"properties",
       {{"type", {{"type", "string"}, {"description", "urn:tpps:error:<code>"}}},
        {"title", {{"type", "string"}}},
        {"status", {{"type", "integer"}, {"minimum", 400}, {"maximum", 599}}},
        {"detail", {{"type", "string"}}},
        {"code", {{"type", "string"}, {"description", "stable machine-readable code (api.md, Errors)"}}},
        {"path", {{"type", "string"}, {"description", "the field (solids[0].points.D), header or parameter at fault"}}},
        {"pointer", {{"type", "string"}, {"description", "RFC 6901 JSON Pointer of a body field"}}},
        {"request_id", {{"type", "string"}}},
        {"available", {{"type", "array"}, {"items", {{"type", "string"}}}, {"description", "406: what can be answered"}}},
        {"error",
         {{"type", "object"},
          {"required", {"code", "message", "path"}},
          {"properties", {{"code", {{"type", "string"}}}, {"message", {{"type", "string"}}}, {"path", {{"type", "string"}}}}}}}}}};
  schemas["IntersectAnswer"] = {
      {"type", "object"},
      {"required", {"method", "renderer", "results"}},
      {"properties",
       {{"method", {{"type", "string"}}},
        {"renderer", {{"type", "string"}}},
        {"results",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"hit", "intervals", "iterations"}},
            {"properties",
             {{"hit", {{"type", "boolean"}}},
              {"t_in", number},
              {"t_out", number},
              {"entry", point},
              {"exit", point},
              {"intervals", {{"type", "array"}, {"items", {{"type", "array"}, {"items", number}, {"minItems", 2}, {"maxItems", 2}}}}},
              {"iterations", {{"type", "integer"}}}}}}}}}}}};
  schemas["Presets"] = {
      {"type", "object"},
      {"required", {"presets", "methods"}},
      {"properties",
       {{"presets",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"name", "points", "weights", "vertices"}},
            {"properties",
             {{"name", {{"type", "string"}}},
              {"points", {{"type", "array"}, {"items", {{"type", "string"}}}}},
              {"weights", {{"type", "object"}, {"additionalProperties", {{"type", "string"}}}}},
              {"vertices", {{"type", "string"}}}}}}}}},
        {"methods",
         {{"type", "array"},
          {"items",
           {{"type", "object"},
            {"required", {"name", "available", "summary"}},
            {"properties", {{"name", {{"type", "string"}}}, {"available", {{"type", "boolean"}}}, {"summary", {{"type", "string"}}}}}}}}}}}};
  schemas["Health"] = {
      {"type", "object"},
      {"required", {"status", "version", "queue"}},
      {"properties",
       {{"status", {{"type", "string"}, {"enum", {"ok", "starting", "recovering", "broken"}}}},
        {"version", {{"type", "string"}}},
        {"queue", {{"type", "object"}, {"properties", {{"waiting", {{"type", "integer"}}}, {"capacity", {{"type", "integer"}}}}}}},
        {"backend", {{"type", "string"}}},
        {"renderer", {{"type", "string"}}},
        {"gl_version", {{"type", "string"}}},
        {"gpu_context_rebuilds", {{"type", "integer"}}},
        {"gpu_context_renewals", {{"type", "integer"}}},
        {"error", {{"type", "object"}}}}}};
  return schemas;
}

json build() {
  json paths;
  json render_post = {{"summary", "Render a scene to PNG or EXR"},
                      {"operationId", "renderPost"},
                      {"parameters", deadline_parameters()},
                      {"requestBody", json_body("Scene", "the scene (api.md, Render request)", example_scene())},
                      {"responses", render_responses(false)}};
  render_post["parameters"].push_back(accept_parameter());
  render_post["parameters"].push_back(if_none_match_parameter("a matching tag answers 412 (a POST is not conditional on a cache)"));
  json render_get = {{"summary", "Render a scene given in the URL (cacheable)"},
                     {"operationId", "renderGet"},
                     {"parameters", deadline_parameters()},
                     {"responses", render_responses(true)}};
  render_get["parameters"].push_back(
      {{"name", "scene"}, {"in", "query"}, {"required", true},
       {"description", "the scene JSON, base64url-encoded (RFC 4648 section 5; '=' padding optional)"},
       {"schema", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_-]*={0,2}$"}, {"maxLength", kMaxSceneParameter}}},
       {"example", base64url_encode(example_scene().dump())}});
  render_get["parameters"].push_back(accept_parameter());
  render_get["parameters"].push_back(if_none_match_parameter("entity tags (or *); a match answers 304"));
  paths["/v1/render"] = {{"get", render_get}, {"post", render_post}};

  json intersect_responses = post_errors({{"200", json_answer("one result per segment", ref("IntersectAnswer"))}});
  add_queue_errors(intersect_responses);
  paths["/v1/intersect"]["post"] = {{"summary", "Intersect segments with a solid"},
                                    {"operationId", "intersect"},
                                    {"parameters", deadline_parameters()},
                                    {"requestBody", json_body("IntersectRequest", "api.md, Intersect request", example_intersect())},
                                    {"responses", intersect_responses}};
  paths["/v1/mesh"]["post"] = {
      {"summary", "The solids' boundary as STL, OBJ, PLY or glTF binary"},
      {"operationId", "mesh"},
      {"requestBody", json_body("MeshRequest", "a scene plus mesh options", [] {
         json scene = example_scene();
         scene["mesh"] = {{"tolerance", 0.05}, {"format", "obj"}};
         return scene;
       }())},
      {"responses",
       post_errors({{"200", {{"description", "the mesh file"}, {"content", binary({"model/stl", "model/obj", "application/x-ply", "model/gltf-binary"})}}}})}};
  paths["/v1/presets"]["get"] = {{"summary", "Presets and methods"},
                                 {"operationId", "presets"},
                                 {"responses", {{"200", json_answer("presets and methods", ref("Presets"))}}}};
  paths["/v1/openapi.json"]["get"] = {
      {"summary", "This document"},
      {"operationId", "openapi"},
      {"responses", {{"200", json_answer("OpenAPI 3.1", {{"type", "object"}})}}}};
  json health = {{"200", json_answer("ready", ref("Health"))},
                 {"503", json_answer("not ready (Retry-After)", ref("Health"))}};
  paths["/healthz"]["get"] = {{"summary", "Readiness (kept for older probes)"}, {"operationId", "healthz"}, {"responses", health}};
  paths["/readyz"]["get"] = {{"summary", "Readiness: the GL context is up"}, {"operationId", "readyz"}, {"responses", health}};
  paths["/livez"]["get"] = {
      {"summary", "Liveness: the process answers"},
      {"operationId", "livez"},
      {"responses",
       {{"200", json_answer("alive", {{"type", "object"},
                                      {"required", {"status", "version"}},
                                      {"properties", {{"status", {{"const", "alive"}}}, {"version", {{"type", "string"}}}}}})}}}};
  paths["/metrics"]["get"] = {
      {"summary", "Prometheus metrics"},
      {"operationId", "metrics"},
      {"responses", {{"200", {{"description", "text exposition format 0.0.4"}, {"content", {{"text/plain", {{"schema", {{"type", "string"}}}}}}}}}}}};
  paths["/"]["get"] = {
      {"summary", "The viewer page"},
      {"operationId", "viewer"},
      {"responses", {{"200", {{"description", "HTML"}, {"content", {{"text/html", {{"schema", {{"type", "string"}}}}}}}}}}}};
  paths["/viewer/{file}"]["get"] = {
      {"summary", "A viewer asset"},
      {"operationId", "viewerAsset"},
      {"parameters",
       {{{"name", "file"},
         {"in", "path"},
         {"required", true},
         {"schema", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_.-]+$"}}},
         {"examples", {{"script", {{"value", "viewer.js"}}}, {"style", {{"value", "viewer.css"}}}}}}}},
      {"responses",
       {{"200", {{"description", "the asset"},
                 {"content", binary({"text/html", "text/javascript", "text/css", "application/json", "image/svg+xml",
                                     "application/octet-stream"})}}},
        {"404", problem("no such asset")}}}};
  return {{"openapi", "3.1.0"},
          {"jsonSchemaDialect", "https://json-schema.org/draft/2020-12/schema"},
          {"info",
           {{"title", "tpps"},
            {"version", TPPS_VERSION},
            {"description", "Renders solids M(u,v,w) = sum P_i f_i(u,v,w) on the GPU (api.md). Errors are RFC 9457 "
                            "problem details. The request schemas are the service's own validation tables: a request "
                            "the service accepts validates; some that validate are still refused by checks a schema "
                            "cannot state (weights summing to 1, expressions, points spanning 3D, pixel limits)."}}},
          {"paths", paths},
          {"components", {{"schemas", component_schemas()}}}};
}
}  // namespace

const json& openapi_document() {
  static const json document = build();
  return document;
}

namespace handlers {
void openapi(Service&, const httplib::Request&, httplib::Response& res) {
  res.set_header("Cache-Control", "no-cache");
  res.set_content(openapi_document().dump(), "application/json");
}
}  // namespace handlers

}  // namespace tpps::server
