// tpps fragment program, part 3 of 4: method "march" — robust for curvilinear and
// non-convex solids. Steps along the segment inside the solid's bounds, classifies each
// sample as inside/outside by solving M(u, v, w) = X (Newton, warm-started from the previous
// sample), and bisects where the class changes. Reports every interval (up to 4 here).

const float kMarchBand = 1e-6;  // parameters within [-band, 1 + band] count as inside

// Solves M(p) = X for p starting at `p`; true when it converged (p then holds the root).
bool march_invert(int solid, vec3 X, inout vec3 p, inout int iterations) {
  for (int i = 0; i < 16; ++i) {
    mat3 dM;
    vec3 r = solid_eval(solid, p, dM) - X;
    float det = determinant(dM);
    if (!(abs(det) > 1e-30)) return false;
    vec3 step = inverse(dM) * r;
    p -= step;
    iterations += 1;
    if (any(isnan(p)) || any(greaterThan(abs(p), vec3(8.0)))) return false;
    if (length(step) < 1e-6) return true;
  }
  return false;
}

// Inside test of the point at t; `p` is the warm start and receives the parameters.
bool march_inside(int solid, vec3 P, vec3 D, float t, inout vec3 p, inout int iterations) {
  vec3 q = p;
  bool ok = march_invert(solid, P + t * D, q, iterations);
  if (!ok) {  // a cold start from the centre before calling it outside
    q = vec3(0.5);
    ok = march_invert(solid, P + t * D, q, iterations);
  }
  if (!ok) return false;
  p = q;
  return all(greaterThanEqual(q, vec3(-kMarchBand))) && all(lessThanEqual(q, vec3(1.0 + kMarchBand)));
}

// The parameter face nearest to p, and the outward-ish normal there (against `D` if entering).
int march_face(int solid, vec3 p, vec3 D, bool entering, out vec3 normal) {
  vec3 c = clamp(p, 0.0, 1.0);
  vec3 dist = min(c, 1.0 - c);
  int axis = dist.x <= dist.y && dist.x <= dist.z ? 0 : (dist.y <= dist.z ? 1 : 2);
  int face = 2 * axis + (c[axis] > 0.5 ? 1 : 0);
  c[axis] = float(face & 1);
  mat3 dM;
  solid_eval(solid, c, dM);
  vec3 a, b;
  face_columns(dM, face, a, b);
  vec3 n = cross(a, b);
  if (length(n) > 0.0) {
    n = normalize(n);
    if ((dot(n, D) > 0.0) == entering) n = -n;
  } else {
    n = entering ? -normalize(D) : normalize(D);
  }
  normal = n;
  return face;
}

Hit method_intersect(int solid, vec3 P, vec3 Q, vec2 span) {
  Hit h = no_hit();
  vec3 D = Q - P;
  int steps = max(u_march_steps, 2);
  float dt = (span.y - span.x) / float(steps);
  vec3 p = vec3(0.5);
  bool inside = march_inside(solid, P, D, span.x, p, h.iterations);
  vec3 p_inside = p;
  float start = span.x;  // start of the current interval
  vec3 start_uvw = p;
  int start_face = -1;
  vec3 start_normal = -normalize(D);
  if (inside && span.x > 0.0) {  // the box entry is already inside the solid: it is the boundary
    start_face = march_face(solid, p, D, true, start_normal);
  }
  for (int i = 1; i <= steps; ++i) {
    float t = span.x + dt * float(i);
    vec3 q = p;
    bool now = march_inside(solid, P, D, t, q, h.iterations);
    if (now == inside) {
      p = q;
      if (now) p_inside = q;
      continue;
    }
    // Bisect between t - dt (class `inside`) and t (class `now`).
    float a = t - dt, b = t;
    vec3 pin = inside ? p_inside : q;
    for (int k = 0; k < 20; ++k) {
      float m = 0.5 * (a + b);
      vec3 r = pin;
      bool c = march_inside(solid, P, D, m, r, h.iterations);
      if (c) pin = r;
      if (c == inside) a = m; else b = m;
    }
    float boundary = inside ? a : b;  // the inside end of the bracket
    if (!inside) {  // entering
      start = boundary;
      start_uvw = clamp(pin, 0.0, 1.0);
      start_face = march_face(solid, pin, D, true, start_normal);
    } else {  // leaving: close the interval
      vec3 n_out;
      int exit_face = march_face(solid, pin, D, false, n_out);
      hit_add_interval(h, start, boundary, start_face, exit_face, start_uvw, clamp(pin, 0.0, 1.0), start_normal);
    }
    inside = now;
    p = q;
    if (now) p_inside = q;
  }
  if (inside) hit_add_interval(h, start, span.y, start_face, -1, start_uvw, clamp(p, 0.0, 1.0), start_normal);
  return h;
}

vec3 method_normal(int solid, vec3 P, vec3 Q, Hit h, vec3 basis_i, vec3 basis_j, vec3 basis_k) {
  return h.normal;
}
