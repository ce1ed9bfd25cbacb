#include "renderer/peer/embree_peer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <embree3/rtcore.h>
#include <glm/geometric.hpp>

#include "renderer/reference/reference_detail.h"
#include "renderer/reference/solve3.h"

namespace tpps::peer {

namespace rd = reference::detail;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// One crossing reported by Embree (float t along the local ray).
struct RawHit {
  unsigned prim;
  float u, v;
};

// The intersect context with the list the filter appends to (context first: Embree passes
// a pointer to it, which is the pointer to the whole struct).
struct CollectContext {
  RTCIntersectContext context;
  std::vector<RawHit>* hits;
};

void collect_all(const RTCFilterFunctionNArguments* args) {
  auto* c = reinterpret_cast<CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    c->hits->push_back({RTCHitN_primID(args->hit, args->N, i), RTCHitN_u(args->hit, args->N, i),
                        RTCHitN_v(args->hit, args->N, i)});
    args->valid[i] = 0;  // reject: traversal goes on and reports the next crossing
  }
}

// One crossing in double: t on the segment, +1 exit / -1 entry.
struct Event {
  double t;
  int kind;
  bool polished;  // t from the true face (hull planes, or a converged polish), not the mesh
};

}  // namespace

struct EmbreePeer::Impl {
  Solid solid;  // owned copy: SolidEval keeps a reference
  rd::SolidEval eval;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  glm::dvec3 centre{0.0};
  double inv_size = 1.0;
  glm::dvec3 box_lo{0.0}, box_hi{0.0};  // the mesh's box, grown

  explicit Impl(const Solid& s) : solid(s), eval(solid) {}
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // The part [ta, tb] of the line P + t·(Q − P) inside the grown box; false when it misses.
  bool clip(const Segment& s, double& ta, double& tb) const {
    const glm::dvec3 d = s.q - s.p;
    ta = -INFINITY, tb = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0) {
        if (s.p[a] < box_lo[a] || s.p[a] > box_hi[a]) return false;
        continue;
      }
      double t0 = (box_lo[a] - s.p[a]) / d[a], t1 = (box_hi[a] - s.p[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      ta = std::max(ta, t0), tb = std::min(tb, t1);
    }
    return ta <= tb && std::isfinite(ta) && std::isfinite(tb);
  }

  RTCRayHit local_ray(const Segment& s, double from, double to) const {
    const glm::dvec3 d = s.q - s.p;
    const glm::dvec3 o = (s.p + from * d - centre) * inv_size, dir = d * inv_size;
    RTCRayHit rh{};
    rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
    rh.ray.dir_x = float(dir.x), rh.ray.dir_y = float(dir.y), rh.ray.dir_z = float(dir.z);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = float((to - from) * (1.0 + 1e-6));
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    return rh;
  }

  // Newton/LM on M(face; x, y) = P + t·d from the seed; hops to the neighbouring face when
  // the root leaves the face's square. False when it does not converge.
  bool polish(int face, glm::dvec3 uvw, const Segment& s, double& t, double window, double scale) const {
    const glm::dvec3 d = s.q - s.p;
    const double tol = rd::kResidualTol * scale;
    for (int hop = 0; hop < 3; ++hop) {
      int ax, ay;
      rd::face_axes(face, ax, ay);
      auto f = [&](const glm::dvec3& z, glm::dvec3& r, glm::dmat3& J) {
        glm::dvec3 dm[3];
        bool need[3] = {false, false, false};
        need[ax] = need[ay] = true;
        const glm::dvec3 m = eval.point_jacobian(rd::face_uvw(face, z.x, z.y), dm, need);
        r = m - s.p - z.z * d;
        J = glm::dmat3(dm[ax], dm[ay], -d);
        return std::isfinite(r.x + r.y + r.z);
      };
      const double margin = 0.25;  // the root may lie just past the edge: then hop
      const glm::dvec3 lo(-margin, -margin, t - window), hi(1 + margin, 1 + margin, t + window);
      const rd::SolveResult res = rd::solve3(f, glm::dvec3(uvw[ax], uvw[ay], t), lo, hi, tol, 40, 0.0);
      if (!res.converged) return false;
      const double x = res.z.x, y = res.z.y, band = 1e-9;
      if (x >= -band && x <= 1 + band && y >= -band && y <= 1 + band) {
        t = res.z.z;
        return true;
      }
      // Over an edge: continue on the face across it from the clamped point.
      uvw = rd::face_uvw(face, std::clamp(x, 0.0, 1.0), std::clamp(y, 0.0, 1.0));
      const bool over_x = x < -band || x > 1 + band;
      const int axis = over_x ? ax : ay;
      const double val = over_x ? x : y;
      face = 2 * axis + (val > 1 ? 1 : 0);
    }
    return false;
  }
};

EmbreePeer::EmbreePeer(const Solid& solid, double relative_tolerance) : impl_(std::make_unique<Impl>(solid)) {
  auto t0 = Clock::now();
  mesh_ = peer_mesh(solid, relative_tolerance);
  mesh_seconds_ = seconds_since(t0);
  Impl& I = *impl_;
  I.centre = 0.5 * (mesh_.lo + mesh_.hi);
  I.inv_size = 1.0 / std::max(mesh_.diameter, 1e-300);
  const glm::dvec3 grow(1e-3 * mesh_.diameter + 2.0 * mesh_.chord_tolerance);
  I.box_lo = mesh_.lo - grow, I.box_hi = mesh_.hi + grow;

  t0 = Clock::now();
  I.device = rtcNewDevice(nullptr);
  if (!I.device) throw std::runtime_error("embree: rtcNewDevice failed");
  I.scene = rtcNewScene(I.device);
  rtcSetSceneFlags(I.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(I.scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh_.vertices.size()));
  for (std::size_t i = 0; i < mesh_.vertices.size(); ++i) {
    const glm::dvec3 l = (mesh_.vertices[i] - I.centre) * I.inv_size;
    v[3 * i] = float(l.x), v[3 * i + 1] = float(l.y), v[3 * i + 2] = float(l.z);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh_.triangles.size()));
  for (std::size_t i = 0; i < mesh_.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = mesh_.triangles[i][k];
  rtcCommitGeometry(geom);
  rtcAttachGeometry(I.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(I.scene);
  bvh_seconds_ = seconds_since(t0);
}

EmbreePeer::~EmbreePeer() = default;

std::optional<double> EmbreePeer::first_hit(const Segment& s) const {
  double ta, tb;
  if (!impl_->clip(s, ta, tb) || tb < 0.0 || ta > 1.0) return std::nullopt;
  const double from = std::max(ta, 0.0), to = std::min(tb, 1.0);
  RTCRayHit rh = impl_->local_ray(s, from, to);
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return from + double(rh.ray.tfar);  // the local ray starts at t = from with direction Q − P (scaled)
}

PeerAnswer EmbreePeer::trace(const Segment& s) const {
  PeerAnswer out;
  const Impl& I = *impl_;
  const glm::dvec3 d = s.q - s.p;
  const double len = glm::length(d);
  double ta, tb;
  if (len == 0.0 || !I.clip(s, ta, tb) || tb < 0.0 || ta > 1.0) return out;
  const double to = std::min(tb, 1.0);
  std::vector<RawHit> raw;
  CollectContext cc;
  rtcInitIntersectContext(&cc.context);
  cc.context.filter = collect_all;
  cc.hits = &raw;
  RTCRayHit rh = I.local_ray(s, ta, to);
  rtcIntersect1(I.scene, &cc.context, &rh);
  // A primitive referenced by several BVH leaves may be reported more than once.
  std::sort(raw.begin(), raw.end(), [](const RawHit& a, const RawHit& b) { return a.prim < b.prim; });
  raw.erase(std::unique(raw.begin(), raw.end(), [](const RawHit& a, const RawHit& b) { return a.prim == b.prim; }),
            raw.end());

  const double scale = std::max({mesh_.diameter, glm::length(s.p - I.centre), glm::length(s.q - I.centre)});
  // Two crossings closer than this in t are one (reported by several triangles): rounding
  // apart when both are on the true face (1e-7 of the scale: near a tangency the polish
  // stops about √ε off), the tessellation's error when either is a mesh t.
  const double merge_true = 1e-7 * scale / len, merge_mesh = (1e-9 * scale + 2.0 * mesh_.chord_tolerance) / len;
  std::vector<Event> events;
  for (const RawHit& h : raw) {
    const auto& tri = mesh_.triangles[h.prim];
    const glm::dvec3 a = mesh_.vertices[tri[0]], b = mesh_.vertices[tri[1]], c = mesh_.vertices[tri[2]];
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double denom = glm::dot(n, d);
    if (denom == 0.0) continue;  // in the triangle's plane: no crossing
    double t = glm::dot(n, a - s.p) / denom;
    bool polished = true;
    if (!mesh_.exact) {
      const auto& cu = mesh_.parameters.corner_uvw[h.prim];
      const glm::dvec3 seed = (1.0 - h.u - h.v) * cu[0] + double(h.u) * cu[1] + double(h.v) * cu[2];
      const double window = (8.0 * mesh_.chord_tolerance + 1e-9 * scale) / len;
      double tp = t;
      polished = I.polish(mesh_.parameters.face[h.prim], seed, s, tp, window, scale);
      if (polished)
        t = tp;
      else
        ++out.unpolished;
    }
    events.push_back({t, denom > 0.0 ? +1 : -1, polished});
  }
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.t < y.t; });
  // Crossings at one t (within the merge window) form a cluster: a crossing through an edge
  // or vertex shared by triangles is reported by each of them. A cluster with more entries
  // than exits enters, more exits leaves, as many of both touches (no change).
  auto merge = [&](const Event& a, const Event& b) { return a.polished && b.polished ? merge_true : merge_mesh; };
  bool inside = false;
  double start = 0.0;
  std::vector<std::pair<double, double>> all;
  for (std::size_t i = 0; i < events.size();) {
    std::size_t j = i;
    int net = 0;
    while (j < events.size() && (j == i || events[j].t - events[j - 1].t <= merge(events[j - 1], events[j])))
      net -= events[j++].kind;
    const double t = events[i].t;
    i = j;
    if (net == 0) continue;
    ++out.crossings;
    if (net > 0) {
      if (inside) ++out.defects;
      else inside = true, start = t;
    } else {
      if (!inside) ++out.defects;
      else inside = false, all.push_back({start, t});
    }
  }
  if (inside) {
    if (tb < 1.0) ++out.defects;  // the box exit must be outside
    all.push_back({start, to});
  }
  for (const auto& [a, b] : all)
    if (b >= 0.0 && a <= 1.0) out.intervals.push_back({std::max(a, 0.0), std::min(b, 1.0)});
  return out;
}

}  // namespace tpps::peer
