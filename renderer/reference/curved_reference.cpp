// The curvilinear reference (see curved_reference.h): face roots, merged and sorted by t,
// paired into inside-intervals by midpoint inside tests; threaded over segments.
#include "renderer/reference/curved_reference.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include <glm/geometric.hpp>

#include "renderer/reference/reference_detail.h"

namespace tpps::reference {

namespace {
using namespace detail;

struct Prepared {
  Prepared(const Solid& solid, const ReferenceOptions& options)
      : eval(solid), scale(solid_scale(solid)), faces(eval, options, scale), inside(eval, scale) {}
  SolidEval eval;
  double scale;
  FaceSet faces;
  InsideTest inside;
};

double max_abs(const glm::dvec3& p) { return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}); }

void fill_end(const Prepared& prep, const Root* root, const glm::dvec3& x, int& face, glm::dvec3& uvw) {
  if (root) {
    face = root->face;
    uvw = face_uvw(root->face, root->x, root->y);
  } else {  // an end of the segment inside the solid
    face = -1;
    glm::dvec3 p(0.0);
    if (prep.inside.inside(x, &p)) uvw = p;
  }
}

SegmentHit intersect_one(const Prepared& prep, const Segment& s) {
  SegmentHit hit;
  const glm::dvec3 D = s.q - s.p;
  const double len = glm::length(D);
  if (!(len > 0.0) || !std::isfinite(len)) {  // a point: inside or not
    glm::dvec3 uvw(0.0);
    if (std::isfinite(len) && prep.inside.inside(s.p, &uvw)) {
      hit.hit = true;
      hit.intervals = {{0.0, 0.0}};
      hit.uvw_in = hit.uvw_out = uvw;
      hit.solid = 0;
    }
    return hit;
  }
  const double scale = std::max({prep.scale, max_abs(s.p), max_abs(s.q)});
  std::vector<Root> roots;
  prep.faces.roots(s, scale, roots, hit.iterations);
  std::sort(roots.begin(), roots.end(), [](const Root& a, const Root& b) {
    return a.t != b.t ? a.t < b.t : a.face < b.face;
  });
  // Merge roots within t_tol (chained); the representative is the lowest face index.
  const double t_tol = kMergeTol * scale / len;
  std::vector<double> br = {0.0};            // breakpoints 0 < ... < 1
  std::vector<const Root*> at = {nullptr};   // the root at each breakpoint
  br.reserve(roots.size() + 2);
  at.reserve(roots.size() + 2);
  for (std::size_t i = 0; i < roots.size();) {
    std::size_t j = i + 1;
    const Root* rep = &roots[i];
    while (j < roots.size() && roots[j].t - roots[j - 1].t <= t_tol) {
      if (roots[j].face < rep->face) rep = &roots[j];
      ++j;
    }
    const double t = roots[i].t;
    if (t <= t_tol) {
      if (!at[0]) at[0] = rep;
    } else {
      br.push_back(t);
      at.push_back(rep);
    }
    i = j;
  }
  if (br.back() >= 1.0 - t_tol && br.size() > 1) {
    br.back() = 1.0;
  } else {
    br.push_back(1.0);
    at.push_back(nullptr);
  }
  // Classify each gap by its midpoint; join inside gaps.
  const std::size_t gaps = br.size() - 1;
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // breakpoint indices [a, b]
  for (std::size_t g = 0; g < gaps; ++g) {
    const double tm = 0.5 * (br[g] + br[g + 1]);
    if (!prep.inside.inside(s.p + tm * D)) continue;
    if (!runs.empty() && runs.back().second == g)
      runs.back().second = g + 1;
    else
      runs.push_back({g, g + 1});
  }
  if (runs.empty()) {
    if (roots.empty()) return hit;
    // Touching only: the first contact.
    const std::size_t k = at[0] ? 0 : 1;
    hit.hit = true;
    hit.solid = 0;
    hit.t_in = hit.t_out = br[k];
    hit.intervals = {{br[k], br[k]}};
    hit.face_in = hit.face_out = at[k]->face;
    hit.uvw_in = hit.uvw_out = face_uvw(at[k]->face, at[k]->x, at[k]->y);
    glm::dvec3 n = prep.faces.normal(at[k]->face, at[k]->x, at[k]->y);
    hit.normal = glm::dot(n, D) > 0.0 ? -n : n;
    return hit;
  }
  hit.hit = true;
  hit.solid = 0;
  for (const auto& r : runs) hit.intervals.push_back({br[r.first], br[r.second]});
  hit.t_in = hit.intervals.front().first;
  hit.t_out = hit.intervals.back().second;
  const std::size_t a = runs.front().first, b = runs.back().second;
  fill_end(prep, at[a], s.p + br[a] * D, hit.face_in, hit.uvw_in);
  fill_end(prep, at[b], s.p + br[b] * D, hit.face_out, hit.uvw_out);
  if (at[a]) {
    glm::dvec3 n = prep.faces.normal(at[a]->face, at[a]->x, at[a]->y);
    hit.normal = glm::dot(n, D) > 0.0 ? -n : n;
  }
  return hit;
}

template <class Body>
void parallel_for(std::size_t n, int threads, const Body& body) {
  unsigned hw = threads > 0 ? static_cast<unsigned>(threads) : std::thread::hardware_concurrency();
  hw = std::max(1u, std::min<unsigned>(hw, static_cast<unsigned>((n + 7) / 8)));
  constexpr std::size_t kChunk = 8;
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (;;) {
      const std::size_t begin = next.fetch_add(kChunk);
      if (begin >= n) return;
      try {
        for (std::size_t i = begin; i < std::min(n, begin + kChunk); ++i) body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);
        return;
      }
    }
  };
  if (hw <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(hw);
    for (unsigned t = 0; t < hw; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}
}  // namespace

std::vector<SegmentHit> reference_intersect(const Solid& solid, const std::vector<Segment>& segments,
                                            const ReferenceOptions& options) {
  const Prepared prep(solid, options);
  std::vector<SegmentHit> out(segments.size());
  parallel_for(segments.size(), options.threads, [&](std::size_t i) { out[i] = intersect_one(prep, segments[i]); });
  return out;
}

std::vector<SegmentHit> reference_intersect_scene(const std::vector<Solid>& solids,
                                                  const std::vector<Segment>& segments,
                                                  const ReferenceOptions& options) {
  std::vector<SegmentHit> best(segments.size());
  for (std::size_t k = 0; k < solids.size(); ++k) {
    std::vector<SegmentHit> hits = reference_intersect(solids[k], segments, options);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      if (!hits[i].hit) continue;
      if (!best[i].hit || hits[i].t_in < best[i].t_in) {
        best[i] = std::move(hits[i]);
        best[i].solid = static_cast<int>(k);
      }
    }
  }
  return best;
}

}  // namespace tpps::reference
