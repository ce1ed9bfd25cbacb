// POST /v1/mesh: the scene's solids as a triangle mesh (CPU only: runs on the HTTP worker,
// not the render queue). Body: a scene plus an optional "mesh": {"tolerance", "format"}.
#include <nlohmann/json.hpp>

#include "renderer/core/error.h"
#include "renderer/scene/json_text.h"
#include "renderer/mesh/mesh_export.h"
#include "server/routes.h"

namespace tpps::server::handlers {

void mesh(Service& /*service*/, const httplib::Request& req, httplib::Response& res) {
  // TODO(shared): routes_render.cpp's require_json/parse_body belong in routes.h; the same
  // two checks, kept short here until they move.
  if (req.has_header("Content-Type")) {
    std::string type = req.get_header_value("Content-Type");
    for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    type = type.substr(0, type.find(';'));
    while (!type.empty() && type.back() == ' ') type.pop_back();
    if (type != "application/json" && !(type.size() > 5 && type.compare(type.size() - 5, 5, "+json") == 0))
      throw HttpError{415, "unsupported_media_type",
                      "expected Content-Type: application/json, got '" + req.get_header_value("Content-Type") + "'",
                      "Content-Type"};
  }
  nlohmann::json body;
  try {
    body = parse_json_text(req.body);
  } catch (const nlohmann::json::out_of_range& e) {
    throw UserError("", std::string("invalid JSON: ") + e.what(), "invalid_json");
  }
  MeshOptions options;
  const Scene scene = parse_mesh_request(body, options);
  const Mesh m = mesh_scene(scene, options);
  const std::string bytes = encode_mesh(m, options.format);
  res.set_header("X-Mesh-Triangles", std::to_string(m.triangles.size()));
  res.set_header("X-Mesh-Vertices", std::to_string(m.vertices.size()));
  res.set_header("Content-Disposition", "attachment; filename=\"mesh." + to_string(options.format) + "\"");
  res.set_content(bytes, mesh_content_type(options.format));
}

}  // namespace tpps::server::handlers
