#pragma once
// The OpenAPI 3.1 description of `tpps serve` (GET /v1/openapi.json): every route's
// parameters, bodies and answers. The request schemas are the validator's field tables
// (renderer/scene/request_fields.h) as JSON Schema, so the document and the checks agree.
#include <nlohmann/json.hpp>

namespace tpps::server {

/// The whole document (built once; the same for every request).
const nlohmann::json& openapi_document();

}  // namespace tpps::server
