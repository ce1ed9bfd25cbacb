#include "renderer/accuracy/accuracy_report.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "renderer/accuracy/trace.h"
#include "renderer/geometry/camera.h"
#include "renderer/oracle/exact.h"
#include "renderer/api/frame_producer.h"
#include "renderer/plan/render_plan.h"

namespace tpps {

void ErrorStats::add(double e) {
  ++count;
  max = std::max(max, e);
  sum += e;
  sum_sq += e * e;
}

nlohmann::json ErrorStats::to_json() const {
  const double n = count ? static_cast<double>(count) : 1.0;
  return {{"max", max}, {"mean", sum / n}, {"rms", std::sqrt(sum_sq / n)}};
}

namespace {
// A full render's normal and depth channels (for the normal comparison).
ResolvedScene resolved_with(Scene scene, Method method) {
  scene.method = method;
  return resolve_scene(std::move(scene));
}

Frame render_normals(RenderDevice& device, const Scene& scene, Method method) {
  return render_frame(device, resolved_with(scene, method), kOutDepth | kOutNormal).frame;
}

glm::dvec3 heat_color(const Comparison& c, const Tolerance& tol, double depth_scale) {
  if (c.verdict == Verdict::Ambiguous) return {0.2, 0.4, 1.0};
  if (c.verdict == Verdict::Wrong) {
    if (c.non_finite) return {1.0, 1.0, 1.0};
    if (c.hole) return {1.0, 0.0, 0.0};
    if (c.spurious) return {1.0, 0.0, 1.0};
    return {1.0, 0.5, 0.0};
  }
  if (!c.both_hit) return {0.05, 0.05, 0.05};
  const double e = c.t_error * depth_scale / tol.depth_relative;  // 1 = at the tolerance
  const double v = e > 0.0 ? std::clamp((std::log10(e) + 6.0) / 6.0, 0.0, 1.0) : 0.0;
  return {v, 0.3 + 0.7 * v, 0.0};
}
}  // namespace

AccuracyReport run_accuracy(RenderDevice& device, const Scene& scene, const AccuracyOptions& options) {
  AccuracyReport r;
  r.method = resolved_with(scene, options.method).method;
  r.against = resolved_with(scene, options.against).method;
  r.tolerance = options.tolerance;
  r.width = scene.image.width;
  r.height = scene.image.height;
  r.max_iterations = scene.method_options.max_iterations;
  std::vector<Polytope> polytopes;
  for (std::size_t i = 0; i < scene.solids.size(); ++i)
    polytopes.push_back(solid_polytope(scene.solids[i], "solids[" + std::to_string(i) + "]"));

  const PixelTrace traced = trace_pixels(device, scene, options.method);  // auto: per solid
  const std::vector<Segment>& segments = traced.segments;
  const auto& mine = traced.hits;
  const auto ref = trace_pixels(device, scene, options.against).hits;
  const Frame normals = render_normals(device, scene, options.method);
  const Frame ref_normals = render_normals(device, scene, options.against);

  if (options.heatmap) {
    r.heatmap.width = r.width;
    r.heatmap.height = r.height;
    r.heatmap.color.assign(segments.size() * 4, 1.0f);
  }
  const ReferenceFn exact_near = exact_reference(scene.solids);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Comparison c = compare_hit(mine[i], ref[i], segments[i], polytopes, options.tolerance, exact_near);
    r.tally.add(c);
    r.hits_method += mine[i].hit;
    r.hits_reference += ref[i].hit;
    r.epsilon_max = std::max(r.epsilon_max, c.epsilon);
    ++r.iterations[mine[i].iterations];
    r.face_systems += 6 * static_cast<long>(scene.solids.size());
    r.face_systems_at_max_estimate += mine[i].iterations / std::max(1, r.max_iterations);
    const double length = glm::length(segments[i].q - segments[i].p);
    const double diameter = ref[i].hit ? polytopes[std::max(ref[i].solid, 0)].diameter : 1.0;
    if (c.both_hit && !c.non_finite) {
      r.t_error.add(c.t_error);
      r.world_error.add(c.t_error * length);
    }
    if (c.verdict == Verdict::Agree && c.both_hit && normals.depth[4 * i + 3] >= 0 && ref_normals.depth[4 * i + 3] >= 0) {
      const glm::dvec3 a(normals.normal[4 * i], normals.normal[4 * i + 1], normals.normal[4 * i + 2]);
      const glm::dvec3 b(ref_normals.normal[4 * i], ref_normals.normal[4 * i + 1], ref_normals.normal[4 * i + 2]);
      if (glm::length(a) > 0.0 && glm::length(b) > 0.0)
        r.normal_deg.add(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / M_PI);
    }
    if (options.heatmap) {
      const glm::dvec3 h = heat_color(c, options.tolerance, length / diameter);
      const float rgba[4] = {float(h.r), float(h.g), float(h.b), 1.0f};
      std::copy_n(rgba, 4, r.heatmap.color.begin() + 4 * i);
    }
  }
  return r;
}

nlohmann::json accuracy_json(const AccuracyReport& r) {
  nlohmann::json histogram = nlohmann::json::object();
  for (const auto& [steps, count] : r.iterations) histogram[std::to_string(steps)] = count;
  const Tally& t = r.tally;
  return {
      {"method", to_string(r.method)},
      {"against", to_string(r.against)},
      {"image", {{"width", r.width}, {"height", r.height}}},
      {"tolerance",
       {{"ambiguous_ulps", r.tolerance.ambiguous_ulps},
        {"depth_relative", r.tolerance.depth_relative},
        {"epsilon_max", r.epsilon_max},
        {"rule", "a touch (chord <= depth_relative * solid diameter) counts as a miss; a mismatch is a hit/miss "
                 "disagreement, another solid, or |dt| * |Q-P| > depth_relative * solid diameter; it is ambiguous "
                 "only when the exact answer for the segment moved by eps = ambiguous_ulps * 2^-23 * S (404 "
                 "perturbations: shifted, one end moved, tilted; 12 more tilted to cross at the method's entry and "
                 "exit; S = max |coordinate| of the solid's vertices and "
                 "the segment's endpoints) agrees with the method, else wrong"}}},
      {"coverage",
       {{"pixels", t.segments},
        {"hits_method", r.hits_method},
        {"hits_reference", r.hits_reference},
        {"agree", t.agree},
        {"mismatches", t.ambiguous + t.wrong},
        {"ambiguous", t.ambiguous},
        {"wrong", t.wrong},
        {"wrong_holes", t.wrong_holes},
        {"wrong_spurious", t.wrong_spurious},
        {"wrong_depth", t.wrong_depth},
        {"non_finite", t.non_finite}}},
      {"depth", {{"pixels_both_hit", r.t_error.count}, {"t", r.t_error.to_json()}, {"world", r.world_error.to_json()}}},
      {"normal",
       {{"pixels", r.normal_deg.count},
        {"max_deg", r.normal_deg.max},
        {"mean_deg", r.normal_deg.count ? r.normal_deg.sum / r.normal_deg.count : 0.0}}},
      {"solver",
       {{"iterations_histogram", histogram},
        {"max_iterations", r.max_iterations},
        {"face_systems", r.face_systems},
        {"face_systems_at_max_estimate", r.face_systems_at_max_estimate},
        {"share_at_max_estimate",
         r.face_systems ? double(r.face_systems_at_max_estimate) / double(r.face_systems) : 0.0},
        {"note", "per-pixel steps are summed over the six face systems (the GPU reports only the sum); "
                 "face systems at max_iterations are estimated as floor(steps / max_iterations)"}}},
      {"heatmap_legend",
       {{"dark", "both miss"},
        {"green_to_yellow", "both hit: depth error, log scale from 1e-6 to 1 times the tolerance"},
        {"blue", "ambiguous mismatch"},
        {"red", "wrong: hole (method misses)"},
        {"magenta", "wrong: spurious hit"},
        {"orange", "wrong: depth beyond tolerance or other solid"},
        {"white", "wrong: NaN/Inf"}}},
  };
}

}  // namespace tpps
