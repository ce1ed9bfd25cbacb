#pragma once
// End-to-end rows of tpps_bench: what a user waits for, from a parsed scene to encoded
// bytes (plan, compile, render, read-back, encode), PNG and EXR at 640x480 and 1080p.
#include <string>

#include <nlohmann/json.hpp>

#include "renderer/gl/render_device.h"

namespace tpps::bench {

/// Rows {scene, format, width, height, method, total_ms, plan_ms, compile_ms, render_ms,
/// readback_ms, encode_ms, bytes} (medians of `repeats` after a warm-up that compiles), for
/// each scene file `examples`/NAME.json in `scenes`; one progress line each on stderr.
nlohmann::json end_to_end_rows(RenderDevice& device, const std::string& examples,
                               const std::vector<std::string>& scenes, int repeats);

/// Rows {format, compression, width, height, encode_ms, encode_cpu_ms, bytes}: one 1080p frame
/// of the first scene encoded with every PNG and EXR compression (median of `repeats`).
nlohmann::json encoder_rows(RenderDevice& device, const std::string& examples, const std::string& scene, int repeats);

}  // namespace tpps::bench
