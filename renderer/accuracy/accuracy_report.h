#pragma once
// `tpps accuracy`: a scene rendered with a method and with the reference (the exact
// oracle) through the same pixel rays, compared pixel by pixel. No I/O here.
#include <map>

#include <nlohmann/json.hpp>

#include "renderer/accuracy/compare.h"
#include "renderer/gl/render_device.h"
#include "renderer/scene/scene.h"

namespace tpps {

/// What to compare.
struct AccuracyOptions {
  Method method = Method::NewtonFd;
  Method against = Method::Exact;
  Tolerance tolerance;
  bool heatmap = false;
};

/// Running max / mean / RMS of a non-negative error.
struct ErrorStats {
  long count = 0;
  double max = 0.0, sum = 0.0, sum_sq = 0.0;
  void add(double e);
  nlohmann::json to_json() const;
};

/// The report (see accuracy_json for the documented form).
struct AccuracyReport {
  Method method = Method::NewtonFd, against = Method::Exact;
  Tolerance tolerance;
  int width = 0, height = 0;
  long hits_method = 0, hits_reference = 0;
  Tally tally;               // one entry per pixel
  double epsilon_max = 0.0;  // largest ε among the mismatches
  ErrorStats t_error, world_error, normal_deg;
  std::map<int, long> iterations;  // per-pixel solver steps (sum over face systems) -> pixels
  int max_iterations = 100;
  long face_systems = 0, face_systems_at_max_estimate = 0;
  Frame heatmap;  // color only; empty unless options.heatmap
};

/// Pixel rays from camera.h pixel_segment, rounded to float (exactly what the GPU's
/// segment mode receives), traced with both methods through render_api intersect_hits;
/// normals from full renders (plan_render / exact_render). Every solid must be convex and
/// faceted (the ambiguity test needs its polytope): UserError otherwise.
AccuracyReport run_accuracy(RenderDevice& device, const Scene& scene, const AccuracyOptions& options);

/// {"method", "against", "image", "tolerance", "coverage", "depth", "normal", "solver",
/// "heatmap_legend"}.
nlohmann::json accuracy_json(const AccuracyReport& report);

}  // namespace tpps
