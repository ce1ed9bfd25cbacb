#pragma once
// Segments traced through every solid of a scene with one method (GPU segment mode or the
// CPU oracle, through render_api), nearest entry wins: the harness's one way to ask a
// method.
#include <vector>

#include "renderer/gl/render_device.h"
#include "renderer/scene/scene.h"
#include "renderer/geometry/segment_hit.h"

namespace tpps {

/// One SegmentHit per segment; hit.solid is the index into `solids`, iterations the sum
/// over solids.
std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, Method method,
                                       const MethodOptions& options);
/// The same with a method per solid (`methods[s]` traces `solids[s]`).
std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, const std::vector<Method>& methods,
                                       const MethodOptions& options);

/// The pixel rays of `scene` (camera.h pixel_segment, float-rounded) and each one's answer
/// from `method` as a render resolves it (auto: per solid): traced in segment mode, or for a
/// rasterized method (tessellate, raster-newton) read from the rendered image; its fragments
/// compute the rays in float in the program's coordinates, so there they are rounded (and
/// given back in world coordinates, in double).
struct PixelTrace {
  std::vector<Segment> segments;  // row 0 at the top
  std::vector<SegmentHit> hits;
  bool rasterized = false;  // the method that ran rasterized its rays itself (in its own frame)
};
PixelTrace trace_pixels(RenderDevice& device, const Scene& scene, Method method);

/// The segment as the GPU receives it: endpoints rounded to float.
Segment float_rounded(const Segment& segment);
/// A point rounded to float (each coordinate).
glm::dvec3 float_rounded(const glm::dvec3& point);

}  // namespace tpps
