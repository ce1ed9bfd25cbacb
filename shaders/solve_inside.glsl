// tpps fragment program, shared by "newton" and "march": is a point inside the solid?
// Solves M(u, v, w) = X by Newton (analytic Jacobian) and checks (u, v, w) ∈ [0, 1]³; a
// boundary between an inside and an outside point by bisection; the face nearest a point.

const float kInsideBand = 1e-6;  // parameters within [-band, 1 + band] count as inside

// Solves M(p) = X starting at `p`; true when it converged (p then holds the root and dM
// the derivatives there, or one step before).
bool invert_point(int solid, vec3 X, inout vec3 p, out mat3 dM, inout int iterations) {
  bool boxed = false;
  float xx = dot(X, X);
  for (int i = 0; i < 16; ++i) {
    vec3 r = solid_eval(solid, p, dM) - X;
    // Converged on the residual, at float32 rounding (|r| below ~1e-6 (|X| + |dM|), squared
    // norms: no square roots in the loop): near a collapsed face (a tetrahedron's edge or apex,
    // a pole) a parameter moves M little, so rounding alone makes steps of 1e-5 in it and the
    // step never settles, though M(p) = X holds.
    if (i > 0 && dot(r, r) <= 4e-12 * (xx + dot(dM[0], dM[0]) + dot(dM[1], dM[1]) + dot(dM[2], dM[2]))) return true;
    float det = determinant(dM);
    if (!(abs(det) > 0.0)) return false;
    vec3 step = inverse(dM) * r;
    p -= step;
    iterations += 1;
    if (any(isnan(p))) return false;
    // Near a collapsed face (det -> 0) a step overshoots far out of the cube. The iterate is
    // kept in the cube grown by 1/2 (a trust region); a root beyond it is outside the solid
    // anyway, so a second step in a row that leaves it ends the search.
    vec3 kept = clamp(p, vec3(-0.5), vec3(1.5));
    if (kept != p) {
      if (boxed) return false;
      boxed = true;
      p = kept;
      continue;
    }
    boxed = false;
    if (length(step) < 1e-6) {  // a stalled step is not a root: check the residual too
      mat3 unused;
      return length(solid_eval(solid, p, unused) - X) <= 1e-5 * (length(X) + length(dM[0]) + length(dM[1]) + length(dM[2]));
    }
  }
  return false;
}

// Inside test of P + t D; `p` is the warm start and receives the parameters.
bool inside_at(int solid, vec3 P, vec3 D, float t, inout vec3 p, inout int iterations) {
  vec3 q = p;
  mat3 dM;
  bool ok = invert_point(solid, P + t * D, q, dM, iterations);
  // Cold starts before calling it outside: the centre, then two points of the diagonal. Near a
  // collapsed face (a pole's axis) Newton's first step from the centre can land across the
  // collapse, where the Jacobian is singular, and then oscillate: from the centre it failed for
  // 0.7 % of the points inside a sphere sector (all with w < 0.22, near its pole); from the
  // three starts, for none of 3,000.
  for (int k = 0; k < 3 && !ok; ++k) {
    if (k == 0 && p == vec3(0.5)) continue;  // the warm start was the centre
    q = vec3(k == 0 ? 0.5 : (k == 1 ? 0.25 : 0.75));
    ok = invert_point(solid, P + t * D, q, dM, iterations);
  }
  if (!ok) return false;
  p = q;
  if (all(greaterThanEqual(q, vec3(-kInsideBand))) && all(lessThanEqual(q, vec3(1.0 + kInsideBand)))) return true;
  // Near a collapsed face a parameter that hardly moves M is known only to rounding / |dM_i|:
  // a point on the boundary there (a segment in a face plane near the apex) comes out a little
  // outside in it. For a column of dM shorter than 0.3 of the longest the band is measured in
  // space (how far clamping that parameter moves M); the others keep the parameter band, which
  // a ray grazing a face just outside must not enter.
  vec3 excess = max(-q, q - 1.0);
  vec3 len = vec3(length(dM[0]), length(dM[1]), length(dM[2]));
  float longest = max(max(len.x, len.y), len.z);
  return all(lessThanEqual(excess * len, kInsideBand * max(len, vec3(0.3 * longest))));
}

// The boundary between P + t_inside D (inside) and P + t_outside D (outside), by bisection
// on the inside test; `p` holds the parameters of the inside end and receives those of the
// last inside point.
float bisect_boundary(int solid, vec3 P, vec3 D, float t_inside, float t_outside, inout vec3 p, inout int iterations) {
  for (int k = 0; k < 24; ++k) {
    float m = 0.5 * (t_inside + t_outside);
    vec3 q = p;
    if (inside_at(solid, P, D, m, q, iterations)) {
      t_inside = m;
      p = q;
    } else {
      t_outside = m;
    }
  }
  return 0.5 * (t_inside + t_outside);
}

// The parameter face nearest to p, and the normal there (against D when entering).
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
