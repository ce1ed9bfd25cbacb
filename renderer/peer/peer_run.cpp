#include "renderer/peer/peer_run.h"

#include <chrono>
#include <cstdio>

#include "renderer/accuracy/trace.h"
#include "renderer/geometry/camera.h"
#include "renderer/oracle/exact.h"
#include "renderer/core/error.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/methods.h"

namespace tpps::peer {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

void MethodTally::add(const MethodTally& o) {
  rays += o.rays, agree += o.agree, ambiguous += o.ambiguous, wrong += o.wrong;
  holes += o.holes, spurious += o.spurious, depth += o.depth, non_finite += o.non_finite;
  refused_scenes += o.refused_scenes;
  gpu_seconds += o.gpu_seconds;
  max_error_over_tau = std::max(max_error_over_tau, o.max_error_over_tau);
}

void PeerStats::add(const PeerStats& o) {
  scenes += o.scenes, rays += o.rays, triangles += o.triangles, crossings += o.crossings;
  defects += o.defects, unpolished += o.unpolished;
  mesh_seconds += o.mesh_seconds, bvh_seconds += o.bvh_seconds;
  trace_seconds += o.trace_seconds, first_hit_seconds += o.first_hit_seconds;
}

std::vector<Method> peer_methods(bool faceted) {
  std::vector<Method> m = {Method::Newton, Method::NewtonFd, Method::March, Method::RasterNewton, Method::Auto};
  if (faceted) m.push_back(Method::Planes);
  return m;
}

SceneResult run_peer_scene(RenderDevice& device, const PeerScene& ps, const std::vector<Method>& methods,
                           int keep_wrong, double relative_tolerance) {
  SceneResult out;
  const EmbreePeer peer(ps.scene.solids[0], relative_tolerance);
  out.peer.scenes = 1;
  out.peer.triangles = static_cast<long>(peer.mesh().triangles.size());
  out.peer.mesh_seconds = peer.mesh_seconds();
  out.peer.bvh_seconds = peer.bvh_seconds();

  // The rays: pixel rays (as the GPU computes them, float-rounded) then the segments.
  const ResolvedCamera cam = resolve_scene(ps.scene).camera;
  std::vector<Segment> pixels;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) pixels.push_back(float_rounded(pixel_segment(cam, x, y)));
  std::vector<Segment> rays = pixels;
  rays.insert(rays.end(), ps.segments.begin(), ps.segments.end());
  out.peer.rays = static_cast<long>(rays.size());

  std::vector<PeerAnswer> answers;
  answers.reserve(rays.size());
  auto t0 = Clock::now();
  for (const Segment& s : rays) {
    answers.push_back(peer.trace(s));
    out.peer.crossings += answers.back().crossings;
    out.peer.defects += answers.back().defects;
    out.peer.unpolished += answers.back().unpolished;
  }
  out.peer.trace_seconds = since(t0);
  t0 = Clock::now();
  long first = 0;
  for (const Segment& s : rays) first += peer.first_hit(s).has_value();
  out.peer.first_hit_seconds = since(t0);
  (void)first;

  for (Method m : methods) {
    MethodTally& tally = out.methods[m];
    std::vector<SegmentHit> hits;
    bool own = false;               // a rasterized method ran: its own pixel rays
    std::vector<Segment> own_rays;  // then those, and the segments
    std::vector<PeerAnswer> own_answers;
    t0 = Clock::now();
    try {
      PixelTrace pt = trace_pixels(device, ps.scene, m);
      if (pt.segments.size() != pixels.size()) throw InternalError("peer: pixel rays differ from the GPU's");
      own = pt.rasterized;
      if (own) {  // its own pixel rays (trace.h), traced again by the peer below
        own_rays = std::move(pt.segments);
      } else {
        for (std::size_t i = 0; i < pixels.size(); ++i)  // the peer must trace exactly the GPU's rays
          if (pt.segments[i].p != pixels[i].p || pt.segments[i].q != pixels[i].q)
            throw InternalError("peer: pixel rays differ from the GPU's");
      }
      if (!method_info(m).rasterized) {  // raster-newton and tessellate render images only
        auto seg = trace_segments(device, ps.scene.solids, ps.segments, m, ps.scene.method_options);
        pt.hits.insert(pt.hits.end(), seg.begin(), seg.end());
        if (own) own_rays.insert(own_rays.end(), ps.segments.begin(), ps.segments.end());
      }
      hits = std::move(pt.hits);
    } catch (const UserError&) {
      ++tally.refused_scenes;
      continue;
    }
    tally.gpu_seconds = since(t0);
    for (std::size_t i = 0; i < own_rays.size(); ++i)  // the segments' answers are known already
      own_answers.push_back(i < pixels.size() ? peer.trace(own_rays[i]) : answers[i]);
    const std::vector<Segment>& judged = own ? own_rays : rays;
    const std::vector<PeerAnswer>& truth = own ? own_answers : answers;
    if (hits.size() != judged.size()) throw InternalError("peer: GPU answered a different number of rays");
    int kept = 0;
    for (std::size_t i = 0; i < judged.size(); ++i) {
      const PeerComparison c = judge(peer, truth[i], hits[i], judged[i], m);
      ++tally.rays;
      if (c.verdict == PeerVerdict::Agree) {
        ++tally.agree;
        if (c.peer.hit && c.method.hit && c.tau > 0)
          tally.max_error_over_tau = std::max(tally.max_error_over_tau, c.error / c.tau);
      } else if (c.verdict == PeerVerdict::Ambiguous) {
        ++tally.ambiguous;
      } else {
        ++tally.wrong;
        tally.holes += c.hole, tally.spurious += c.spurious, tally.depth += c.depth_off;
        tally.non_finite += c.non_finite;
        if (kept++ < keep_wrong) {
          const SegmentHit ref = ps.faceted ? exact_intersect(ps.scene.solids[0], {judged[i]})[0]
                                            : reference_intersect(ps.scene.solids[0], {judged[i]}, {.threads = 1})[0];
          out.wrong.push_back({ps.family, to_string(m), ps.description, i < pixels.size(), judged[i], c,
                               summarize(ref, judged[i], c.tau)});
        }
      }
    }
  }
  return out;
}

std::string describe(const WrongCase& w) {
  const PeerComparison& c = w.comparison;
  const char* kind = c.non_finite ? "non-finite" : c.hole ? "hole" : c.spurious ? "spurious" : "depth";
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "WRONG %s %s (%s %s): P=(%.9g, %.9g, %.9g) Q=(%.9g, %.9g, %.9g) method hit=%d [%.9g, %.9g] "
                "peer hit=%d [%.9g, %.9g] (%d intervals) reference hit=%d [%.9g, %.9g] |dt|*len=%.3g tau=%.3g scene=",
                w.method.c_str(), w.family.c_str(), kind, w.pixel ? "pixel" : "segment", w.segment.p.x,
                w.segment.p.y, w.segment.p.z, w.segment.q.x, w.segment.q.y, w.segment.q.z, c.method.hit,
                c.method.t_in, c.method.t_out, c.peer.hit, c.peer.t_in, c.peer.t_out, c.peer.intervals, w.reference.hit,
                w.reference.t_in, w.reference.t_out, c.error,
                c.tau);
  return buf + w.solid;
}

}  // namespace tpps::peer
