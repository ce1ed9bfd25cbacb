// tpps fragment program of raster-newton: the grown coarse tessellation of
// raster_newton.vert.glsl is rasterized, and each fragment polishes its seed — the face
// parameters (x, y) and the ray parameter t of the rasterized point — with Newton on its
// face system (solve_face.glsl, analytic Jacobian). A fragment whose polish does not converge
// to a root inside the face (the watertight band) is discarded: the grown triangles cover
// pixels the surface does not. The depth is the polished t, so the driver's two depth passes
// (renderer/gl/driver_passes.cpp draw_rasterized, which sets u_raster_pass) keep the nearest root
// (colour, entry, normal) and the farthest (exit), as for tessellate. Replaces main.glsl.
// A program of RASTER_HULLS (auto's certified convex faceted solids beside curved ones, drawn
// as their hulls' facets by a program of their own) traces them by the closed form instead
// (hull_fragment): planes_intersect, method_planes.glsl renamed.

in vec3 v_world;
in vec2 v_xy;
flat in int v_face;
flat in int v_search_on_failure;  // raster_newton.vert.glsl: 1 where a failed polish runs newton's search on the face

const int kPolishIterations = 16;  // a seed within the chord error converges in a few steps
const float kGrazing = 0.25;        // |cos| of ray and normal below which the face may hold a second root near

// The ray along D meets the face with normal n at a grazing angle (kGrazing).
bool grazing(vec3 n, vec3 D) { return abs(dot(n, D)) < kGrazing * length(n) * length(D); }

uniform int u_raster_pass;  // 0: the nearest root wins (GL_LESS), 1: the farthest (GL_GREATER)
// The solid this draw rasterizes (the vertex stage's v_solid): a uniform, so the dispatch on it
// (solid_eval's switch) is uniform; llvmpipe runs every side of a branch on a
// varying it cannot prove uniform.
uniform int u_solid;
uniform int u_solid_id;  // its index in the scene (the solid channel): u_solid unless the scene's solids run in several programs

// newton's search on this fragment's face: its five seeds over the bounds span, then `extra`
// when `use_extra`, each capped like the polish. An accepted root replaces (root, n) when none
// was `found` yet or when it is nearer (entry pass) or farther (exit pass); true when a root is
// held afterwards.
bool search_face(vec3 P, vec3 D, vec2 span, bool found, vec3 extra, bool use_extra, inout vec3 root, inout vec3 n,
                 inout int iterations) {
  for (int k = 0; k < 6; ++k) {
    if (k == 5 && !use_extra) break;
    vec3 r2, n2, inward2;
    if (!newton_face_steps(u_solid, v_face, P, D, k < 5 ? face_seed(k, span) : extra, false,
                           min(u_max_iterations, kPolishIterations), r2, n2, inward2, iterations) ||
        !accept_root(u_solid, v_face, P, D, r2))
      continue;
    if (!found || (u_raster_pass == 1 ? r2.z > root.z : r2.z < root.z)) {
      root = r2;
      n = n2;
      found = true;
    }
  }
  return found;
}

// The outputs of a fragment of solid u_solid whose ray enters it at t_in (Lambert shading with
// `normal`) and leaves at t_out. The exit pass overwrites the exit channels of what the entry
// pass wrote for a polished solid (its t_out is t_in there); a hull solid is drawn in the entry
// pass only and writes its exit here.
void write_fragment(vec3 D, float t_in, float t_out, vec3 normal, vec3 uvw_in, int face_in, vec3 uvw_out,
                    int face_out, int iterations) {
  gl_FragDepth = u_raster_pass == 1 ? t_out : t_in;
  float lambert = max(dot(normal, -u_light_dir), 0.0);
  out_color = color_output(vec4(solid_color(u_solid) * (0.15 + 0.85 * lambert), 1.0));
  if (WRITE_DATA) {
    out_depth = vec4(t_in * length(D) * u_length_unit, t_in, t_out, float(u_solid_id));
    out_normal = vec4(normal, float(iterations));
    out_entry = vec4(uvw_in, float(face_in));
    out_exit = vec4(uvw_out, float(face_out));
  }
  if (WRITE_INTERVALS) {
    out_more0 = vec4(t_out, -1.0, -1.0, -1.0);
    out_more1 = vec4(-1.0, -1.0, -1.0, 1.0);
  }
}

#ifdef RASTER_HULLS
// A fragment of a hull facet (entry pass only): the closed form's clip of the pixel's ray
// against the solid's planes gives the entry and the exit of the whole solid, whichever facet
// the fragment belongs to; a ray that misses the polytope is discarded.
void hull_fragment(vec3 P, vec3 Q) {
  Hit h = planes_intersect(u_solid, P, Q, vec2(0.0, 1.0));
  if (!h.hit) discard;
  write_fragment(Q - P, h.t_in, h.t_out, h.normal, h.uvw_in, h.face_in, h.uvw_out, h.face_out, h.iterations);
}
#endif

// A fragment of a polished solid: Newton on its face from the rasterized seed.
void polish_fragment(vec3 P, vec3 Q) {
  vec3 D = Q - P;
  int iterations = 0;
  vec3 seed = vec3(v_xy, dot(v_world - P, D) / dot(D, D));
  vec3 root, n, inward;
  vec2 span;
  bool converged = newton_face_steps(u_solid, v_face, P, D, seed, true, min(u_max_iterations, kPolishIterations),
                                     root, n, inward, iterations);
  bool found = converged && accept_root(u_solid, v_face, P, D, root);
  // A failed polish over a triangle where the face collapses (a pole, an apex: the Jacobian
  // near the seed is nearly singular and Newton leaves the face) or in the border rectangle of
  // a triangle seen edge-on (a silhouette meeting the face's border: the seed is a point of the
  // border, off the sheet the ray meets; raster_newton.vert.glsl), or one that converged to a
  // grazing root just outside the face (near a silhouette at the face's border the ray meets
  // the surface twice, and the seed of a grown border may reach the crossing beyond the border
  // while the other lies inside): newton's search on this face (its five seeds over the bounds
  // span) decides, as for newton itself.
  bool grazing_outside = converged && !found && grazing(n, D);
  if (!found && (v_search_on_failure != 0 || grazing_outside) && solid_span(u_solid, P, Q, span)) {
    found = search_face(P, D, span, found, seed, false, root, n, iterations);
  }
  // The exit pass: a polish that converged to the face's other crossing of the ray outside the
  // face (the seed nearer that one) gets one more try from the seed mirrored away from it.
#ifdef RASTER_EXIT_PASS
  if (!found && converged && u_raster_pass == 1) {
    vec3 r2, n2, inward2;
    if (newton_face_steps(u_solid, v_face, P, D, 2.0 * seed - root, true, min(u_max_iterations, kPolishIterations),
                          r2, n2, inward2, iterations) &&
        accept_root(u_solid, v_face, P, D, r2)) {
      root = r2;
      n = n2;
      found = true;
    }
  }
#endif
  if (!found) discard;
  // Near a silhouette of the face the ray meets it twice, and both crossings may lie over one
  // chord triangle, whose plane seeds only one of them: a grazing root sends the fragment to
  // newton's search on this face (its five seeds over the bounds span, each capped like the
  // polish), and the pass keeps the nearest or the farthest root found. Newton from every one
  // of those seeds may still reach the same crossing of the pair: a sixth seed, the rasterized
  // one mirrored away from the polished root, lies on the other side of the fold.
  if (grazing(n, D) && solid_span(u_solid, P, Q, span)) {
    search_face(P, D, span, true, 2.0 * seed - root, true, root, n, iterations);
  }
  // The exit pass keeps the farthest root, where the ray leaves the solid (it ends outside it):
  // a polish that reached an entering root, the nearer crossing of a pair across a fold,
  // looks for another root of the face from the same seed with that one deflated (at a
  // sphere's silhouette the exit was otherwise lost, t_out = t_in: 26 pixels of three probe
  // views of the sphere sector at 320x240, 7 with it). When that finds none farther, the ray
  // is inside the solid beyond that root and leaves it farther on: exit_beyond finds where, as
  // newton finds the other end of a lone crossing (the cylinder sector seen from theta 0.3,
  // phi 0.5: its far crossing lies 0.006 inside the border u = 0, and neither deflation nor
  // newton's seven seeds on the face reach it). Traces only: images draw no exit pass, and
  // their programs hold none of this (RASTER_EXIT_PASS, shader_codegen.cpp).
  int face = v_face;
#ifdef RASTER_EXIT_PASS
  if (u_raster_pass == 1 && face_crossing_direction(u_solid, v_face, face_uvw(v_face, root.xy), D) > 0) {
    vec3 r2 = root, n2 = n;
    if (deflated_root(u_solid, v_face, P, D, seed, root, kPolishIterations, r2, n2, iterations) && r2.z > root.z) {
      root = r2;
      n = n2;
    } else if (solid_span(u_solid, P, Q, span)) {
      exit_beyond(u_solid, P, D, span, kPolishIterations, root, n, face, iterations);
    }
  }
#endif
  vec3 normal = length(n) > 0.0 ? normalize(n) : -normalize(D);
  if (dot(normal, D) > 0.0) normal = -normal;  // against the ray, as newton reports it
  vec3 uvw = face_uvw(face, root.xy);
  write_fragment(D, root.z, root.z, normal, uvw, face, uvw, face, iterations);
}

void main() {
  vec3 P, Q;
  fragment_segment(vec2(0.5), P, Q);
#ifdef RASTER_HULLS
  hull_fragment(P, Q);  // a program of hulls only: the polish is never called
#else
  polish_fragment(P, Q);
#endif
}
