// tpps fragment program, part 3 of 4: method "newton" — the paper's six face systems done
// right: the analytic Jacobian (symbolic derivatives of the weights, generated as
// solid_eval), convergence on the step and the residual, a watertight acceptance band at
// face borders, seeds inside the solid's bounds span (several for curved solids), the
// normal from dM/dx × dM/dy at the hit instead of three extra solves. Convex semantics:
// entry = first root, exit = last root (method "march" reports every interval of a
// non-convex solid). Segments that start or end inside the solid are decided by a point
// inversion (solve_inside.glsl) at their ends — only in programs where some segment end can
// lie inside a solid's bounds (ENDS_MAY_BE_INSIDE; llvmpipe pays for a branch on every pixel).

// Roots this close in t (a touch, or one crossing found on two faces at their shared edge)
// count as one crossing, whose partner newton then looks for; on a short segment far from the
// origin, at least the reach of the convergence test's residual (solve_face.glsl) in t.
const float kLoneCrossing = 1e-5;

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  bool curved = SOLID_CURVED[solid];
  int nseeds = SOLID_SEEDS[solid];
  float lone = max(kLoneCrossing, 1.6e-6 * (length(P) + length(Q)) / length(D));
  for (int face = 0; face < 6; ++face) {
    if (!face_may_hit(solid, face, P, D)) continue;
    for (int k = 0; k < nseeds; ++k) {
      vec3 r, n, inward;
      if (!face_root(solid, face, k, P, D, span, curved, r, n, inward, h.iterations)) continue;
      // A root on a face whose plane holds the ray is a point of the chord, not a crossing:
      // the crossings are on the neighbouring faces (or the segment ends on the face).
      if (length(n) > 0.0 && abs(dot(n, D)) <= 1e-6 * length(n) * length(D)) continue;
      if (dot(n, D) > 0.0) n = -n;  // against the ray at the entry
      h.hit = true;
      if (r.z < h.t_in) {
        h.t_in = r.z;
        h.face_in = face;
        h.uvw_in = face_uvw(face, r.xy);
        h.normal = length(n) > 0.0 ? normalize(n) : -normalize(D);
      }
      if (r.z > h.t_out) {
        h.t_out = r.z;
        h.face_out = face;
        h.uvw_out = face_uvw(face, r.xy);
      }
    }
  }
  // A chord within `lone` that leaves first and enters last is a ray passing just outside a
  // vertex or an edge: the watertight band accepts each face's root a little beyond its border,
  // in the order of the face planes the ray crosses there (out of one before into the next).
  // A ray through the corner crosses them the other way round. (Proved for a convex faceted
  // solid; on a curved one it also drops an exit and re-entry closer than `lone` whose outer
  // partners were missed, which newton's convex semantics would not report right either.)
  // The directions are computed
  // here only, at the two roots (a planar face: at its centre, where its parametrization does
  // not collapse), in one loop: llvmpipe pays for state kept through the search above and for
  // every inlined copy of solid_eval, on every pixel.
  if (h.hit && h.t_out - h.t_in <= lone && h.face_in != h.face_out) {
    int dir_in = 0, dir_out = 0;
    for (int e = 0; e < 2; ++e) {
      int face = e == 0 ? h.face_in : h.face_out;
      int dir = face_crossing_direction(solid, face, curved ? (e == 0 ? h.uvw_in : h.uvw_out) : face_uvw(face, vec2(0.5)), D);
      if (e == 0) dir_in = dir; else dir_out = dir;
    }
    if (dir_in < 0 && dir_out > 0) {
      int iterations = h.iterations;
      h = no_hit();
      h.iterations = iterations;
    }
  }
  // One crossing on a curved solid: its partner may sit where a face collapses (a pole), where
  // Newton does not converge. The inside test just past (or before) the crossing tells, and
  // bisection finds the missed boundary. (Faceted solids skip it: every planar face has its
  // one root, and llvmpipe pays for a branch on every pixel.)
  // A partner bisected to within `lone` of an end of the segment is that end: the segment
  // starts (ends) inside, face -1.
  if (curved && h.hit && h.t_out - h.t_in <= lone) {
    float eps = 1e-4 * (span.y - span.x);
    vec3 q = h.uvw_in;
    if (h.t_out + eps < span.y && inside_at(solid, P, D, h.t_out + eps, q, h.iterations)) {
      h.t_out = bisect_boundary(solid, P, D, h.t_out + eps, span.y, q, h.iterations);
      vec3 n;
      h.face_out = h.t_out >= 1.0 - lone ? -1 : march_face(solid, q, D, false, n);
      if (h.face_out < 0) h.t_out = 1.0;
      h.uvw_out = clamp(q, 0.0, 1.0);
      return h;
    }
    q = h.uvw_in;
    if (h.t_in - eps > span.x && inside_at(solid, P, D, h.t_in - eps, q, h.iterations)) {
      h.t_in = bisect_boundary(solid, P, D, h.t_in - eps, span.x, q, h.iterations);
      h.face_in = h.t_in <= lone ? -1 : march_face(solid, q, D, true, h.normal);
      if (h.face_in < 0) {
        h.t_in = 0.0;
        h.normal = -normalize(D);
      }
      h.uvw_in = clamp(q, 0.0, 1.0);
      return h;
    }
  }
  if (!ENDS_MAY_BE_INSIDE) return h;  // one crossing alone is then a touch: both ends lie outside
  vec3 Dn = normalize(D);
  if (!h.hit) {
    // No crossing found: wholly outside, wholly inside, or one end inside and its crossing
    // missed (Newton does not converge where a face collapses: a pole, an axis). The ends
    // inside the bounds decide; bisection on the inside test finds a missed crossing.
    vec3 p_start = vec3(0.5), p_end = vec3(0.5);
    bool start_inside = span.x <= 0.0 && inside_at(solid, P, D, 0.0, p_start, h.iterations);
    bool end_inside = span.y >= 1.0 && inside_at(solid, P, D, 1.0, p_end, h.iterations);
    if (!start_inside && !end_inside) return h;
    h.hit = true;
    h.t_in = 0.0;
    h.t_out = 1.0;
    h.uvw_in = start_inside ? p_start : p_end;
    h.uvw_out = end_inside ? p_end : p_start;
    h.normal = -Dn;
    if (!end_inside) {  // starts inside: the exit lies before the bounds' exit (or Q)
      vec3 q = p_start;
      h.t_out = bisect_boundary(solid, P, D, 0.0, min(span.y, 1.0), q, h.iterations);
      vec3 n;
      h.face_out = march_face(solid, q, D, false, n);
      h.uvw_out = clamp(q, 0.0, 1.0);
    } else if (!start_inside) {  // ends inside: the entry lies after the bounds' entry (or P)
      vec3 q = p_end;
      h.t_in = bisect_boundary(solid, P, D, 1.0, max(span.x, 0.0), q, h.iterations);
      h.face_in = march_face(solid, q, D, true, h.normal);
      h.uvw_in = clamp(q, 0.0, 1.0);
    }
    return h;
  }
  // The ends inside the bounds: a segment that starts inside the solid enters it at 0 and one
  // that ends inside leaves it at 1, whatever crossings Newton found between (a lone one, or on
  // a non-convex solid an exit and a re-entry); with neither, a lone crossing is a touch. The
  // ends themselves are tested (a point between may be inside while a crossing was missed).
  // An end where a crossing was found (the segment ends on a face) keeps that crossing.
  vec3 p = h.uvw_in;
  if (span.x <= 0.0 && h.t_in > lone && inside_at(solid, P, D, 0.0, p, h.iterations)) {
    h.t_in = 0.0;
    h.face_in = -1;
    h.uvw_in = p;
    h.normal = -Dn;
  }
  p = h.uvw_out;
  if (span.y >= 1.0 && h.t_out < 1.0 - lone && inside_at(solid, P, D, 1.0, p, h.iterations)) {
    h.t_out = 1.0;
    h.face_out = -1;
    h.uvw_out = p;
  }
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}
