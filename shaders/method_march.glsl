// tpps fragment program, part 3 of 4: method "march" — robust for curvilinear and
// non-convex solids; reports every interval (up to 4 in the outputs). The face roots that
// Newton finds (all seeds, all faces) and u_march_steps uniform samples inside the solid's
// bounds span cut the segment into pieces; each piece is classified inside/outside by
// solving M(u, v, w) = X at its midpoint (warm-started). A class change at a root is a
// boundary exactly there; at a plain sample_index (a root Newton missed) it is found by bisection.

const int kMaxRoots = 16;

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  bool curved = SOLID_CURVED[solid];
  // 1. Face roots, sorted by t, duplicates (shared edges, several seeds) merged.
  float rt[kMaxRoots];
  int rface[kMaxRoots];
  vec3 ruvw[kMaxRoots];
  int rdir[kMaxRoots];  // +1 entering, -1 leaving, 0 undecided (degenerate parametrization)
  int nroots = 0;
  int nseeds = SOLID_SEEDS[solid];
  for (int face = 0; face < 6; ++face) {
    if (!face_may_hit(solid, face, P, D)) continue;
    for (int k = 0; k < nseeds; ++k) {
      vec3 r, n, inward;
      if (!face_root(solid, face, k, P, D, span, curved, r, n, inward, h.iterations)) continue;
      // The same crossing found twice (faces meeting at an edge, several seeds): equal t and
      // no opposite direction. An entry and an exit close together are a short chord (a
      // sliver crossed near its thin edge) and both stay.
      int dir = crossing_direction(n, inward, D);
      bool duplicate = false;
      for (int j = 0; j < nroots; ++j)
        duplicate = duplicate || (abs(rt[j] - r.z) < 1e-6 && dir * rdir[j] >= 0);
      if (duplicate || nroots == kMaxRoots) continue;
      vec3 uvw = face_uvw(face, r.xy);
      int j = nroots++;
      while (j > 0 && rt[j - 1] > r.z) {
        rt[j] = rt[j - 1];
        rface[j] = rface[j - 1];
        ruvw[j] = ruvw[j - 1];
        rdir[j] = rdir[j - 1];
        --j;
      }
      rt[j] = r.z;
      rface[j] = face;
      ruvw[j] = uvw;
      rdir[j] = dir;
    }
  }
  // An unmatched crossing at an end where the segment runs on past the bounds (an entry with
  // no exit after it, an exit with no entry before it) is either spurious — a root the
  // watertight band accepts just beyond a face's edge, near a vertex — or its partner was
  // missed (Newton does not converge where a face collapses, at a pole): the class of the
  // segment just beyond it decides, and bisection on the inside test finds the missed partner.
  // A ray grazing a vertex crosses several face planes there within a few ulps, so spurious
  // ones come in clusters: they are dropped one by one until the end crossing is matched.
  float eps = 1e-4 * (span.y - span.x);
  // An entry last is genuine when the segment ends inside the solid, which the end itself
  // decides (a point between may be inside while an exit after it was missed). Otherwise the
  // piece just past the entry is inside when its exit was missed (bisection finds it, up to
  // the end or the bounds' exit) and outside when the entry is spurious (a vertex touched in a
  // face's plane).
  for (int guard = 0; guard < kMaxRoots && nroots > 0 && nroots < kMaxRoots && rdir[nroots - 1] > 0; ++guard) {
    int last = nroots - 1;
    vec3 q = ruvw[last];
    float t_end = min(span.y, 1.0);
    if (span.y >= 1.0 && inside_at(solid, P, D, 1.0, q, h.iterations)) break;
    q = ruvw[last];
    if (rt[last] + eps < t_end && inside_at(solid, P, D, rt[last] + eps, q, h.iterations)) {
      rt[nroots] = bisect_boundary(solid, P, D, rt[last] + eps, t_end, q, h.iterations);
      vec3 n;
      rface[nroots] = march_face(solid, q, D, false, n);
      ruvw[nroots] = clamp(q, 0.0, 1.0);
      rdir[nroots] = -1;
      ++nroots;
    } else {
      --nroots;
    }
  }
  // An exit first, likewise: genuine when the segment starts inside the solid; else the piece
  // just before it tells a missed entry from a spurious exit.
  for (int guard = 0; guard < kMaxRoots && nroots > 0 && rdir[0] < 0; ++guard) {
    vec3 q = ruvw[0];
    float t_start = max(span.x, 0.0);
    if (span.x <= 0.0 && inside_at(solid, P, D, 0.0, q, h.iterations)) break;
    q = ruvw[0];
    bool partner = nroots < kMaxRoots && rt[0] - eps > t_start && inside_at(solid, P, D, rt[0] - eps, q, h.iterations);
    float t_entry = partner ? bisect_boundary(solid, P, D, rt[0] - eps, t_start, q, h.iterations) : 0.0;
    if (partner) {  // make room at the front for the missed entry
      for (int j = nroots; j > 0; --j) {
        rt[j] = rt[j - 1];
        rface[j] = rface[j - 1];
        ruvw[j] = ruvw[j - 1];
        rdir[j] = rdir[j - 1];
      }
      vec3 n;
      rt[0] = t_entry;
      rface[0] = march_face(solid, q, D, true, n);
      ruvw[0] = clamp(q, 0.0, 1.0);
      rdir[0] = 1;
      ++nroots;
    } else {
      for (int j = 1; j < nroots; ++j) {
        rt[j - 1] = rt[j];
        rface[j - 1] = rface[j];
        ruvw[j - 1] = ruvw[j];
        rdir[j - 1] = rdir[j];
      }
      --nroots;
    }
  }
  // Two crossings in a row in the same direction (two exits, two entries) have a crossing
  // between them that Newton missed — a short chord across a corner of the annular sector:
  // back in through the inner wall and out through a side face 4e-4 later, the re-entry between
  // two seeds — or one of them is spurious. Just before the second exit (just after the first
  // entry) the segment is inside when one was missed, outside just after the first exit (just
  // before the second entry); bisection on the inside test finds it. Otherwise the walk decides.
  for (int j = 0; j + 1 < nroots && nroots < kMaxRoots; ++j) {
    if (rdir[j] == 0 || rdir[j] != rdir[j + 1] || rt[j + 1] - rt[j] <= 2.0 * eps) continue;
    bool exits = rdir[j] < 0;
    float t_inside = exits ? rt[j + 1] - eps : rt[j] + eps;
    float t_outside = exits ? rt[j] + eps : rt[j + 1] - eps;
    vec3 q = ruvw[exits ? j + 1 : j];
    vec3 q_out = ruvw[exits ? j : j + 1];
    if (!inside_at(solid, P, D, t_inside, q, h.iterations) || inside_at(solid, P, D, t_outside, q_out, h.iterations)) continue;
    float t_missed = bisect_boundary(solid, P, D, t_inside, t_outside, q, h.iterations);
    for (int k = nroots; k > j + 1; --k) {
      rt[k] = rt[k - 1];
      rface[k] = rface[k - 1];
      ruvw[k] = ruvw[k - 1];
      rdir[k] = rdir[k - 1];
    }
    vec3 n;
    rt[j + 1] = t_missed;
    rface[j + 1] = march_face(solid, q, D, exits, n);
    ruvw[j + 1] = clamp(q, 0.0, 1.0);
    rdir[j + 1] = exits ? 1 : -1;
    ++nroots;
    ++j;
  }
  // 2. Fast path: every root's crossing direction is known and they alternate (leave first
  //    when the segment starts inside): the intervals follow from the roots alone.
  bool alternating = nroots > 0;
  for (int j = 0; j < nroots; ++j)
    alternating = alternating && rdir[j] != 0 && (j == 0 || rdir[j] != rdir[j - 1]);
  if (alternating) {
    int j = 0;
    if (rdir[0] < 0) {  // starts inside: [span.x or 0, first exit]
      vec3 n;
      march_face(solid, ruvw[0], D, false, n);
      hit_add_interval(h, span.x, rt[0], -1, rface[0], ruvw[0], ruvw[0], -normalize(D));
      j = 1;
    }
    for (; j < nroots; j += 2) {
      vec3 n_in, n_out;
      march_face(solid, ruvw[j], D, true, n_in);
      bool closed = j + 1 < nroots;
      float t_end = closed ? rt[j + 1] : span.y;  // ends inside: up to the bounds' exit
      hit_add_interval(h, rt[j], t_end, rface[j], closed ? rface[j + 1] : -1, ruvw[j],
                       closed ? ruvw[j + 1] : ruvw[j], n_in);
    }
    return h;
  }
  // 3. Otherwise walk the pieces between consecutive breakpoints (roots and uniform samples).
  int steps = max(u_march_steps, 1);
  float dt = (span.y - span.x) / float(steps);
  int next_root = 0;
  while (next_root < nroots && rt[next_root] <= span.x) ++next_root;
  float a = span.x;
  vec3 p = vec3(0.5);
  bool have_prev = false, prev_inside = false;
  float prev_mid = span.x;
  vec3 prev_p = p;
  bool a_is_root = false;
  int a_root = -1;
  float start = 0.0;
  int start_face = -1;
  vec3 start_uvw = vec3(0.0), start_normal = -normalize(D);
  float touch = -1.0;
  int sample_index = 1;
  for (int guard = 0; guard < 4096 && a < span.y; ++guard) {
    float b_sample = min(span.x + dt * float(sample_index), span.y);
    bool b_is_root = next_root < nroots && rt[next_root] < b_sample;
    float b = b_is_root ? rt[next_root] : b_sample;
    float mid = 0.5 * (a + b);
    vec3 q = a_is_root ? ruvw[a_root] : p;  // a root's parameters are the best warm start
    bool inside = inside_at(solid, P, D, mid, q, h.iterations);
    if (!inside && b_is_root) {  // thin pieces between roots: try from the far root too
      vec3 q2 = ruvw[next_root];
      if (inside_at(solid, P, D, mid, q2, h.iterations)) {
        inside = true;
        q = q2;
      }
    }
    if (!have_prev) {
      if (inside) {  // inside from the first piece on
        start = span.x;
        start_uvw = q;
        if (span.x > 0.0 || a_is_root) start_face = march_face(solid, q, D, true, start_normal);
      }
    } else if (inside != prev_inside) {
      float boundary;
      int face;
      vec3 uvw, normal;
      if (a_is_root) {
        boundary = a;
        face = rface[a_root];
        uvw = ruvw[a_root];
        face = march_face(solid, uvw, D, inside, normal);
      } else {  // no root here: bisect between the two midpoints
        float lo = prev_mid, hi = mid;
        vec3 pin = inside ? q : prev_p;
        for (int k = 0; k < 24; ++k) {
          float m = 0.5 * (lo + hi);
          vec3 r = pin;
          bool c = inside_at(solid, P, D, m, r, h.iterations);
          if (c) pin = r;
          if (c == prev_inside) lo = m; else hi = m;
        }
        boundary = inside ? hi : lo;
        uvw = clamp(pin, 0.0, 1.0);
        face = march_face(solid, pin, D, inside, normal);
      }
      if (inside) {
        start = boundary;
        start_face = face;
        start_uvw = uvw;
        start_normal = normal;
      } else {
        hit_add_interval(h, start, boundary, start_face, face, start_uvw, uvw, start_normal);
      }
    } else if (a_is_root && !inside) {
      touch = a;  // a root with outside on both sides: a tangent contact
    }
    have_prev = true;
    prev_inside = inside;
    prev_mid = mid;
    prev_p = q;
    p = q;
    a_is_root = b_is_root;
    a_root = b_is_root ? next_root : -1;
    if (b_is_root) ++next_root;
    else ++sample_index;
    a = b;
  }
  if (have_prev && prev_inside) {
    int face = -1;
    vec3 n;
    if (span.y < 1.0) face = march_face(solid, p, D, false, n);
    hit_add_interval(h, start, span.y, start_face, face, start_uvw, clamp(p, 0.0, 1.0), start_normal);
  }
  if (!h.hit && touch >= 0.0) {
    vec3 n;
    hit_add_interval(h, touch, touch, -1, -1, vec3(0.0), vec3(0.0), -normalize(D));
  }
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}
