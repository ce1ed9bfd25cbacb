#pragma once
// Segments traced through every solid of a scene with one method (GPU segment mode or the
// CPU oracle, through render_api), nearest entry wins: the harness's one way to ask a
// method.
#include <vector>

#include "renderer/render_device.h"
#include "renderer/scene.h"
#include "renderer/segment_hit.h"

namespace tpps {

/// One SegmentHit per segment; hit.solid is the index into `solids`, iterations the sum
/// over solids.
std::vector<SegmentHit> trace_segments(RenderDevice& device, const std::vector<Solid>& solids,
                                       const std::vector<Segment>& segments, Method method,
                                       const MethodOptions& options);

/// The segment as the GPU receives it: endpoints rounded to float.
Segment float_rounded(const Segment& segment);

}  // namespace tpps
