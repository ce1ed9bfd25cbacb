// tpps fragment program, shared by "newton" and "march": is a point inside the solid?
// Solves M(u, v, w) = X by Newton (analytic Jacobian) and checks (u, v, w) ∈ [0, 1]³.

const float kInsideBand = 1e-6;  // parameters within [-band, 1 + band] count as inside

// Solves M(p) = X starting at `p`; true when it converged (p then holds the root).
bool invert_point(int solid, vec3 X, inout vec3 p, inout int iterations) {
  for (int i = 0; i < 16; ++i) {
    mat3 dM;
    vec3 r = solid_eval(solid, p, dM) - X;
    float det = determinant(dM);
    if (!(abs(det) > 0.0)) return false;
    vec3 step = inverse(dM) * r;
    p -= step;
    iterations += 1;
    if (any(isnan(p)) || any(greaterThan(abs(p), vec3(8.0)))) return false;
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
  bool ok = invert_point(solid, P + t * D, q, iterations);
  if (!ok) {  // a cold start from the centre before calling it outside
    q = vec3(0.5);
    ok = invert_point(solid, P + t * D, q, iterations);
  }
  if (!ok) return false;
  p = q;
  return all(greaterThanEqual(q, vec3(-kInsideBand))) && all(lessThanEqual(q, vec3(1.0 + kInsideBand)));
}
