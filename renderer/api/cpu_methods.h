#pragma once
// The registry of methods that run on the CPU (MethodInfo::Runs::Cpu). The core does not call
// the libraries that implement them: each registers itself here when it is linked in (the
// oracle registers `exact`; CMake links it whole, see renderer/oracle/CMakeLists.txt), and the
// frame producer looks the method up. So the oracle links the core and not the other way.
#include <functional>
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/geometry/segment_hit.h"
#include "renderer/image/frame.h"
#include "renderer/resolve/resolved_scene.h"

namespace tpps {

/// A CPU method's two entry points.
struct CpuMethod {
  Method method = Method::Exact;
  /// A frame with the GPU path's layout for `outputs` (float groups only: kOutColor,
  /// kOutDepth, ...); polls `stop`.
  std::function<Frame(const ResolvedScene&, unsigned outputs, const gl::StopToken&)> render;
  /// Each segment's answer, in order.
  std::function<std::vector<SegmentHit>(const ResolvedIntersect&, const gl::StopToken&)> intersect;
};

/// Adds (or replaces) the implementation of `method.method`; called by static registrars.
void register_cpu_method(CpuMethod method);

/// The registered implementation; throws InternalError when this build links none (a
/// program that did not link the library that provides it).
const CpuMethod& cpu_method(Method method);

/// Whether `method` runs on the CPU (the method table's runs_on).
bool runs_on_cpu(Method method);

}  // namespace tpps
