#pragma once
// The field tables of the request schema (api.md): scene, solid, camera, image, method
// options, light, golden thresholds, mesh options and the intersect and mesh requests.
// The validators read their keys, bounds and choices from here; request_schemas() gives the
// same tables as JSON Schema (the OpenAPI components of `tpps serve`).
#include <string>

#include <nlohmann/json.hpp>

#include "renderer/scene/field_table.h"

namespace tpps::request_fields {

const fields::ObjectSpec& scene();           // a render request
const fields::ObjectSpec& solid();           // SOLID
const fields::ObjectSpec& camera();          // CAMERA
const fields::ObjectSpec& orbit();           // camera.orbit
const fields::ObjectSpec& image();           // image
const fields::ObjectSpec& method_options();  // method_options
const fields::ObjectSpec& light();           // light
const fields::ObjectSpec& golden();          // golden (tpps golden thresholds)
const fields::ObjectSpec& mesh_options();    // the "mesh" member of a mesh request
const fields::ObjectSpec& mesh_request();    // a scene plus "mesh"
const fields::ObjectSpec& intersect();       // an intersect request

/// Every table above as JSON Schema, keyed by its name ("Scene", "Solid", ...); an object
/// field refers to another as `ref_prefix` + name ("#/components/schemas/" for OpenAPI,
/// "#/$defs/" for a standalone schema).
nlohmann::json request_schemas(const std::string& ref_prefix);

}  // namespace tpps::request_fields
