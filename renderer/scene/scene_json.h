#pragma once
// The request schema (api.md): JSON -> validated Scene / IntersectRequest.
// Every rejection is a tpps::UserError naming the JSON path.
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "renderer/scene/json_text.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// Limits from the schema; requests beyond them are refused before any GL work.
inline constexpr int kMaxSolids = 64;
inline constexpr int kMaxPointsPerSolid = 32;
inline constexpr int kMaxImageSide = 8192;
inline constexpr long long kMaxPixels = 1LL << 24;
inline constexpr int kMaxIterations = 10000;
inline constexpr int kMaxTessellation = 1024;                 // quads per face side
inline constexpr long long kMaxTessellationTriangles = 1LL << 23;  // over all solids
inline constexpr std::size_t kMaxSegments = 1u << 20;
/// All weight expressions of a request together (each is also ≤ 4 KiB): bounds the CPU
/// checks and the GLSL compile, which grow with the expressions, before any work.
inline constexpr std::size_t kMaxExpressionBytesPerRequest = 16384;

/// The optional "golden" member of a scene: `tpps golden` thresholds over its defaults.
/// Validated wherever a scene is (a render ignores the values), so no unchecked subtree
/// rides along into hashing or logging.
struct GoldenThresholds {
  std::optional<double> fail, failpercent, hardfail;
};
/// {"fail", "failpercent", "hardfail"}: finite numbers >= 0, failpercent at most 100.
GoldenThresholds parse_golden_thresholds(const nlohmann::json& value, const std::string& path);

/// A render request.
Scene parse_scene(const nlohmann::json& request);
/// An intersect request {"solid", "segments", "method", "method_options"}.
IntersectRequest parse_intersect_request(const nlohmann::json& request);
/// One SOLID at `path` (index picks the default colour).
Solid parse_solid(const nlohmann::json& value, const std::string& path, std::size_t index);
/// "newton-fd" -> Method; error lists the known methods.
Method parse_method(const nlohmann::json& value, const std::string& path);

}  // namespace tpps
