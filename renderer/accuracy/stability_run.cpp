#include "renderer/accuracy/stability_run.h"

#include <cstdio>

#include "renderer/accuracy/trace.h"
#include "renderer/oracle/exact.h"
#include "renderer/oracle/polytope.h"

namespace tpps {

namespace {
constexpr std::size_t kMaxExamples = 4;  // wrong segments kept per row

nlohmann::json vec_json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

nlohmann::json example_json(const StabilityRow::Example& e) {
  nlohmann::json points = nlohmann::json::array();
  for (const glm::dvec3& p : e.solid.points) points.push_back(vec_json(p));
  auto hit = [](const SegmentHit& h) {
    return h.hit ? nlohmann::json{{"hit", true}, {"t_in", h.t_in}, {"t_out", h.t_out}} : nlohmann::json{{"hit", false}};
  };
  return {{"p", vec_json(e.segment.p)}, {"q", vec_json(e.segment.q)}, {"preset", e.solid.preset},
          {"points", std::move(points)}, {"method", hit(e.method)}, {"exact", hit(e.exact)}};
}
}  // namespace

std::vector<StabilityRow> run_stability(RenderDevice& device, const std::vector<StabilityFamily>& families,
                                        const std::vector<Method>& methods, const Tolerance& tolerance,
                                        const MethodOptions& options) {
  std::vector<StabilityRow> rows;
  for (const StabilityFamily& family : families) {
    std::vector<std::vector<SegmentHit>> exact;
    std::vector<std::vector<Polytope>> polytopes;
    std::vector<ReferenceFn> exact_near;
    for (const StabilityCase& c : family.cases) {
      exact.push_back(exact_intersect(c.solid, c.segments));
      polytopes.push_back({solid_polytope(c.solid, "")});
      exact_near.push_back(exact_reference({c.solid}));
    }
    for (Method method : methods) {
      StabilityRow row{family.name, method, {}};
      for (std::size_t k = 0; k < family.cases.size(); ++k) {
        const StabilityCase& c = family.cases[k];
        const auto hits = trace_segments(device, {c.solid}, c.segments, method, options);
        for (std::size_t i = 0; i < hits.size(); ++i) {
          const Comparison cmp = compare_hit(hits[i], exact[k][i], c.segments[i], polytopes[k], tolerance, exact_near[k]);
          row.tally.add(cmp);
          if (cmp.verdict == Verdict::Wrong && row.wrong_examples.size() < kMaxExamples)
            row.wrong_examples.push_back({c.segments[i], c.solid, hits[i], exact[k][i]});
        }
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

nlohmann::json stability_json(const std::vector<StabilityRow>& rows, const Tolerance& tolerance) {
  nlohmann::json out = nlohmann::json::array();
  for (const StabilityRow& r : rows) {
    const Tally& t = r.tally;
    out.push_back({{"family", r.family},           {"method", to_string(r.method)},
                   {"segments", t.segments},       {"agree", t.agree},
                   {"wrong", t.wrong},             {"wrong_holes", t.wrong_holes},
                   {"wrong_spurious", t.wrong_spurious}, {"wrong_depth", t.wrong_depth},
                   {"ambiguous", t.ambiguous},     {"non_finite", t.non_finite},
                   {"both_hit", t.both_hit},       {"max_t_error", t.max_t_error}});
    nlohmann::json examples = nlohmann::json::array();
    for (const StabilityRow::Example& e : r.wrong_examples) examples.push_back(example_json(e));
    out.back()["wrong_examples"] = std::move(examples);
  }
  return {{"tolerance", {{"ambiguous_ulps", tolerance.ambiguous_ulps}, {"depth_relative", tolerance.depth_relative}}},
          {"rows", std::move(out)}};
}

std::string stability_markdown(const std::vector<StabilityRow>& rows) {
  std::string md =
      "| family | method | segments | wrong (holes / spurious / depth) | ambiguous | NaN/Inf | max t error |\n"
      "|---|---|---:|---:|---:|---:|---:|\n";
  for (const StabilityRow& r : rows) {
    const Tally& t = r.tally;
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %s | %ld | %ld (%ld / %ld / %ld) | %ld | %ld | %.3g |\n", r.family.c_str(),
                  to_string(r.method).c_str(), t.segments, t.wrong, t.wrong_holes, t.wrong_spurious, t.wrong_depth,
                  t.ambiguous, t.non_finite, t.max_t_error);
    md += line;
  }
  return md;
}

}  // namespace tpps
