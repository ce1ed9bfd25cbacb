#pragma once
// Embree in the speed-vs-accuracy chart (issue 13): the rays a curved scene's pixels cast,
// traced by Intel Embree against a tessellation of the solid, the way a user of a CPU ray
// tracer would render it. Rows like tpps_bench's, series "embree", swept over the chord
// tolerance of the tessellation (peer_mesh.h), with mesh and BVH build times apart.
#include <nlohmann/json.hpp>

namespace tpps::bench {

/// Rows for `scene` (a one-solid request, named `name`) at each of `sizes`: render_ms = the
/// median of `repeats` traces of every pixel ray (rtcIntersect1, first hit only) on `threads`
/// threads, BVH and mesh build apart (bvh_ms, mesh_ms, triangles). Unless `no_accuracy`, the
/// first-hit t of the pixel rays of an `accuracy_w` × `accuracy_h` image against the CPU
/// reference's t_in (holes, spurious, depth beyond the tolerance of compare.h).
nlohmann::json embree_rows(const nlohmann::json& scene, const std::string& name,
                           const std::vector<std::pair<int, int>>& sizes, int repeats, int threads, bool quick,
                           bool no_accuracy, int accuracy_w, int accuracy_h);

}  // namespace tpps::bench
