#pragma once
// The interface between the planner, the GL driver and the GLSL programs, written once: the
// output targets (location, what a miss writes there) and the uniform names the driver sets
// or reads. shader_codegen emits glsl_interface() after `#version`, so shaders/prelude.glsl
// declares its outputs at LOC_* and shaders/main.glsl writes MISS_* for a segment that meets
// no solid; the driver clears pixels outside the footprint to the same values.
#include <array>
#include <limits>
#include <string>

namespace tpps::shader {

/// Colour locations of the fragment program, in RenderPlan::outputs bit order.
enum Target : int { kColor = 0, kDepth, kNormal, kEntry, kExit, kMore0, kMore1, kTargetCount };

/// One output target.
struct TargetInfo {
  const char* macro;         // LOC_<macro> and MISS_<macro> in GLSL
  std::array<float, 4> miss;  // what a miss writes (colour: u_background instead; normal.w: iterations)
};

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// Per target, in location order.
inline constexpr std::array<TargetInfo, kTargetCount> kTargets = {{
    {"COLOR", {0, 0, 0, 0}},
    {"DEPTH", {kInfinity, -1, -1, -1}},   // Z, t_in, t_out, solid
    {"NORMAL", {0, 0, 0, 0}},             // N, iterations
    {"ENTRY", {0, 0, 0, -1}},             // u v w, face
    {"EXIT", {0, 0, 0, -1}},
    {"MORE0", {-1, -1, -1, -1}},          // interval ends
    {"MORE1", {-1, -1, -1, 0}},           // ..., interval count
}};

/// Uniforms the driver sets or reads (the planner sets the others; the GLSL declares them all).
inline constexpr const char* kBackground = "u_background";          // vec4, set by the planner
inline constexpr const char* kSegmentP = "u_seg_p";                 // sampler2D, segment mode
inline constexpr const char* kSegmentQ = "u_seg_q";
inline constexpr const char* kFootprint = "u_footprint";            // vec2[], NDC polygon
inline constexpr const char* kFootprintCount = "u_footprint_count";
inline constexpr const char* kRasterPass = "u_raster_pass";         // int: rasterized methods' depth pass (0 nearest, 1 farthest)

/// `#define LOC_<T> n` and `#define MISS_<T> vec4(...)` for every target (GLSL text).
std::string glsl_interface();

}  // namespace tpps::shader
