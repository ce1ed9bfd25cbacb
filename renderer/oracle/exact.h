#pragma once
// The exact oracle's public face: `exact`, the CGAL method that runs on the CPU instead of in
// GLSL (its own library, so CGAL stays out of the GPU request path). The oracle registers it
// with the frame producer (register_exact.cpp); tests and the accuracy tools call it directly.
#include <vector>

#include "renderer/image/frame.h"
#include "renderer/core/stop_token.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps {

/// Throws UserError(kind "not_renderable", path) unless `solid` is convex and faceted
/// (e.g. "exact needs a convex faceted solid: face v=1 is curved").
void check_exact_applicable(const Solid& solid, const std::string& path);

/// Exact intervals of each segment with a convex faceted solid (multi-threaded).
std::vector<SegmentHit> exact_intersect(const Solid& solid, const std::vector<Segment>& segments);

/// A frame with the same layout as the GPU path's (RenderPlan outputs mask), from exact
/// intersections of every pixel's ray (the resolved camera's pixel_segment). Stops between
/// rows when `stop` says so (throws gl::DrawCancelled).
Frame exact_render(const ResolvedScene& scene, unsigned outputs, const gl::StopToken& stop);

}  // namespace tpps
