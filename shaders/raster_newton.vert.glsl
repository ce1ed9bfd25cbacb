// tpps vertex program of raster-newton, assembled as #version + the generated solids
// (solid_point) + face_param.glsl + raster_clip.glsl + this file. Like tessellate.vert.glsl there
// is no vertex buffer: u_solid is the solid, gl_VertexID picks face (6), quad (N x N), one of the quad's two
// chord triangles and one of that triangle's 21 vertices: the triangle itself (3), then one
// rectangle (two triangles, 6) per edge, which grows the triangle so that the tessellation
// covers every pixel whose ray meets the face (api.md, "raster-newton"):
//   the chord triangle T differs from the face patch over it by at most ε (the chord bound,
//   renderer/plan/raster_growth.cpp), so the pixel of a point X of the patch lies within
//   u_grow (NDC half widths: ε projected, plus one pixel) of the projection of T. Where T's
//   neighbour across an edge projects to the other side of it, a pixel just beyond the edge
//   lies in the neighbour, which seeds the same sheet of the surface: no growth needed there.
//   Along the face's border and along fold edges (both triangles on one side: a silhouette of
//   the mesh, where a ray may meet the face twice, once per side) T's own rectangle covers
//   the edge grown by u_grow, and its fragments carry T's plane extended (the point of T's
//   plane on the pixel's ray and its extrapolated parameters): a seed on T's sheet. Other
//   rectangles are drawn with zero area (the rasterizer drops them).
// A program of RASTER_HULLS (auto's certified convex faceted solids in a scene with a curved
// one, a program of their own) draws each solid as its hull instead: hull_vertex below.

uniform int u_tessellation;  // N: quads per face side (the camera and u_solid: raster_clip.glsl)
uniform vec2 u_grow[NUM_SOLIDS * 6];  // per solid and face: how far to grow, NDC x and y
// Per solid and face: cells of an 8 x 8 grid over the face where every pixel ray leaves the
// solid (x, y: bits of cells 0..31, 32..63; the entry pass skips them) or enters it (z, w: the
// exit pass skips them); renderer/plan/raster_cull.h proves them per view.
uniform ivec4 u_cull[NUM_SOLIDS * 6];
uniform int u_raster_pass;  // 0: the entry pass, 1: the exit pass (method_raster_newton.glsl)

out vec3 v_world;  // a point of the chord triangle's plane, interpolated: gives the seed's t
out vec2 v_xy;     // the face parameters (x, y) there (extrapolated): the seed's (x, y)
flat out int v_solid;
flat out int v_face;
flat out int v_search_on_failure;  // 1: a failed polish runs newton's search (a collapse at this quad, an edge-on border)

const int kVerticesPerQuad = 42;
// The corners of the quad's two triangles, in order (edge e runs from corner e to e + 1).
const ivec2 TRIANGLE_CORNERS[6] = ivec2[](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
// Across edge e of triangle t: the neighbour's third corner (relative to the quad) at 3 t + e.
const ivec2 ACROSS[6] = ivec2[](ivec2(0, -1), ivec2(2, 1), ivec2(0, 1), ivec2(1, 0), ivec2(1, 2), ivec2(-1, 0));
const int RECT_CORNERS[6] = int[](0, 1, 2, 0, 2, 3);  // two triangles over rectangle corners 0..3

vec2 ndc_of(vec4 clip) { return clip.xy / clip.w; }

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Support of the box [-g.x, g.x] x [-g.y, g.y] along the unit direction d.
float box_support(vec2 g, vec2 d) { return g.x * abs(d.x) + g.y * abs(d.y); }

// The point of the plane of triangle (A, B, C) on the ray through NDC point s, with its
// barycentric coordinates (b, c) of B and C; false when the plane is nearly edge-on to the
// ray or the point lies far outside the triangle (then the caller keeps the edge's point).
bool plane_point(vec2 s, vec3 A, vec3 B, vec3 C, out vec3 X, out vec2 bc) {
  vec3 image = s.x * u_extent.x * u_right + s.y * u_extent.y * u_up;
  vec3 origin = ORTHOGRAPHIC ? u_eye + image : u_eye;
  vec3 dir = ORTHOGRAPHIC ? u_forward : u_forward + image;
  vec3 e1 = B - A, e2 = C - A;
  vec3 nrm = cross(e1, e2);
  float along = dot(dir, nrm);
  X = A;
  bc = vec2(0.0);
  if (!(abs(along) > 1e-4 * length(dir) * length(nrm))) return false;
  float lambda = dot(A - origin, nrm) / along;
  if (!(lambda > 0.0)) return false;
  X = origin + lambda * dir;
  vec3 d = X - A;
  float a11 = dot(e1, e1), a12 = dot(e1, e2), a22 = dot(e2, e2);
  float det = a11 * a22 - a12 * a12;
  bc = vec2(a22 * dot(d, e1) - a12 * dot(d, e2), a11 * dot(d, e2) - a12 * dot(d, e1)) / det;
  return all(lessThan(abs(bc), vec2(3.0)));
}

// Corner `corner` (0..3, RECT_CORNERS) of the rectangle that grows the screen edge sa-sb by the
// box g: the edge extended by g's support along it, and widened by it across.
vec2 grown_corner(vec2 sa, vec2 sb, vec2 g, int corner) {
  vec2 d = sb - sa;
  d = dot(d, d) > 0.0 ? normalize(d) : vec2(1.0, 0.0);  // a collapsed edge: a box around the point
  vec2 across = vec2(-d.y, d.x);
  float along_ext = box_support(g, d), across_ext = box_support(g, across);
  vec2 p = corner == 1 || corner == 2 ? sb + d * along_ext : sa - d * along_ext;
  return p + across * (corner >= 2 ? across_ext : -across_ext);
}

#ifdef RASTER_HULLS
// The convex hull on screen of the 8 points p (gift wrapping, counter-clockwise from the
// leftmost): the indices of its vertices in `outline`, their number returned. Coincident and
// collinear points are passed over (1 where all coincide); at most 8 steps, so rounding can
// make a vertex appear twice but never loops.
int convex_outline(vec2 p[8], out int outline[8]) {
  int start = 0;
  for (int m = 1; m < 8; ++m)
    if (p[m].x < p[start].x || (p[m].x == p[start].x && p[m].y < p[start].y)) start = m;
  int count = 0;
  int cur = start;
  for (int step = 0; step < 8; ++step) {
    outline[count++] = cur;
    int next = cur;  // the point with every other on its left (the farthest of collinear ones)
    for (int m = 0; m < 8; ++m) {
      vec2 a = p[next] - p[cur], b = p[m] - p[cur];
      float turn = cross2(a, b);
      if (turn < 0.0 || (turn == 0.0 && dot(b, b) > dot(a, a))) next = m;
    }
    if (p[next] == p[cur] || p[next] == p[start]) break;  // all coincide, or closed
    cur = next;
  }
  return count;
}

// A solid traced by the closed form (planes) is certified convex faceted: the convex hull of
// its 8 corner images (renderer/geometry/face_planes.cpp). Every corner lies in front of the
// eye (auto draws hulls only then: raster_newton_fits), so the solid's image is exactly the
// convex polygon of the corners' images, and a pixel's ray meets the solid iff its centre lies
// in that polygon. Vertex `index` (kHullVertices = 18 + 48, render_plan.cpp) draws the polygon
// as a fan from its first vertex (6 triangles, 3 vertices each), then one rectangle per edge
// (8, 6 vertices each) that grows it by u_grow (the margin for rounding: the polygon is exact);
// triangles past the polygon's vertex count get zero area. Drawn in the entry pass only: the
// fragment stage clips the pixel's ray against the planes (planes_intersect), which gives the
// entry and the exit of the whole solid.
void hull_vertex(int solid, int index) {
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);  // dropped: past the polygon's vertices
  v_solid = solid;
  v_face = 0;
  v_search_on_failure = 0;
  v_xy = vec2(0.0);
  v_world = vec3(0.0);
  vec2 p[8];
  for (int m = 0; m < 8; ++m) p[m] = ndc_of(clip_of(solid_point(solid, vec3(m & 1, (m >> 1) & 1, (m >> 2) & 1))));
  int outline[8];
  int count = convex_outline(p, outline);
  if (index < 18) {  // fan triangle i: vertices 0, i + 1, i + 2 of the polygon
    int i = index / 3, k = index - 3 * i;
    if (i + 2 >= count) return;
    gl_Position = vec4(p[outline[k == 0 ? 0 : i + k]], 0.0, 1.0);
    return;
  }
  int edge = (index - 18) / 6;
  if (edge >= count) return;
  vec2 sa = p[outline[edge]], sb = p[outline[(edge + 1) % count]];
  gl_Position = vec4(grown_corner(sa, sb, u_grow[solid * 6], RECT_CORNERS[(index - 18) % 6]), 0.0, 1.0);
}
#endif

// Quad q of a face has an edge far shorter than its longest while the quad itself keeps an
// area: the face's parametrization collapses there (a pole, an apex), where Newton's polish
// from a seed near the collapse may leave the face. (A face collapsed as a whole, an edge of
// the solid such as a cylinder's axis, has no area and no root, and is not drawn:
// RenderPlan::solid_draws.)
int quad_collapses(int solid, int face, ivec2 q, float h) {
  vec3 p00 = solid_point(solid, face_uvw(face, vec2(q) * h));
  vec3 p10 = solid_point(solid, face_uvw(face, vec2(q + ivec2(1, 0)) * h));
  vec3 p11 = solid_point(solid, face_uvw(face, vec2(q + ivec2(1, 1)) * h));
  vec3 p01 = solid_point(solid, face_uvw(face, vec2(q + ivec2(0, 1)) * h));
  vec4 e = vec4(length(p10 - p00), length(p11 - p10), length(p01 - p11), length(p00 - p01));
  float longest = max(max(e.x, e.y), max(e.z, e.w));
  bool short_edge = min(min(e.x, e.y), min(e.z, e.w)) < 1e-3 * longest;
  bool area = length(cross(p11 - p00, p01 - p10)) > 1e-3 * longest * longest;
  return short_edge && area ? 1 : 0;
}

// Quad q of an n x n grid over the face (kCullCells x kCullCells cells: generated) may be
// skipped in this pass: every cell of u_cull overlapped by it or by a quad next to it is marked.
// Its own cells prove that its patch holds no root the pass keeps; its neighbours' cells that
// none of theirs does either, since across an edge that is no fold a pixel of a root near the
// edge may lie in the neighbour's triangle instead of its own (api.md, raster-newton).
bool quad_culled(int solid, int face, ivec2 q, int n) {
  ivec4 mask = u_cull[solid * 6 + face];
  ivec2 words = u_raster_pass == 0 ? mask.xy : mask.zw;
  if (words == ivec2(0)) return false;
  ivec2 q_lo = max(q - 1, ivec2(0)), q_hi = min(q + 1, ivec2(n - 1));
  ivec2 lo = (q_lo * kCullCells) / n, hi = ((q_hi + 1) * kCullCells + n - 1) / n - 1;
  for (int j = lo.y; j <= hi.y; ++j)
    for (int i = lo.x; i <= hi.x; ++i) {
      int bit = j * kCullCells + i;
      int word = bit < 32 ? words.x : words.y;
      if (((word >> (bit & 31)) & 1) == 0) return false;
    }
  return true;
}

void main() {
#ifdef RASTER_HULLS
  hull_vertex(u_solid, gl_VertexID);
  return;
#endif
  int n = u_tessellation;
  int per_face = kVerticesPerQuad * n * n;
  int face = gl_VertexID / per_face;
  int k = gl_VertexID - face * per_face;
  int quad = k / kVerticesPerQuad;
  int j = k - quad * kVerticesPerQuad;
  ivec2 q = ivec2(quad % n, quad / n);
  int tri = j / 21;
  int r = j - 21 * tri;
  int solid = u_solid;
  v_solid = solid;
  v_face = face;
  float h = 1.0 / float(n);
  if (quad_culled(solid, face, q, n)) {  // both triangles, growth included: dropped
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    v_xy = vec2(0.0);
    v_world = vec3(0.0);
    v_search_on_failure = 0;
    return;
  }
  if (r < 3) {  // the chord triangle
    v_xy = vec2(q + TRIANGLE_CORNERS[3 * tri + r]) * h;
    v_search_on_failure = quad_collapses(solid, face, q, h);
    v_world = solid_point(solid, face_uvw(face, v_xy));
    gl_Position = clip_of(v_world);
    return;
  }
  int edge = (r - 3) / 6;
  int corner = RECT_CORNERS[(r - 3) % 6];
  // Edge a-b of the triangle, its third corner c, the neighbour's third corner o.
  vec2 xa = vec2(q + TRIANGLE_CORNERS[3 * tri + edge]) * h;
  vec2 xb = vec2(q + TRIANGLE_CORNERS[3 * tri + (edge + 1) % 3]) * h;
  vec2 xc = vec2(q + TRIANGLE_CORNERS[3 * tri + (edge + 2) % 3]) * h;
  ivec2 o = q + ACROSS[3 * tri + edge];
  bool border = any(lessThan(o, ivec2(0))) || any(greaterThan(o, ivec2(n)));
  vec3 wa = solid_point(solid, face_uvw(face, xa));
  vec3 wb = solid_point(solid, face_uvw(face, xb));
  vec3 wc = solid_point(solid, face_uvw(face, xc));
  // Growth fragments polish from seeds off the face: only the box around a collapsed edge (a
  // pole seen end-on) and the border rectangle of a triangle seen edge-on (below) run the
  // search when that fails.
  v_search_on_failure = length(wb - wa) < 1e-3 * max(length(wc - wa), length(wc - wb)) ? quad_collapses(solid, face, q, h) : 0;
  vec4 ca = clip_of(wa), cb = clip_of(wb);
  vec2 sa = ndc_of(ca), sb = ndc_of(cb);
  bool grow = border;
  if (!border) {
    vec2 sc = ndc_of(clip_of(wc));
    vec2 so = ndc_of(clip_of(solid_point(solid, face_uvw(face, vec2(o) * h))));
    // A fold when both third corners lie on one side of the edge; a zero (a degenerate
    // triangle, e.g. at a pole) counts as one too.
    grow = cross2(sb - sa, sc - sa) * cross2(sb - sa, so - sa) >= 0.0;
  }
  v_xy = xa;
  v_world = wa;
  if (!grow) {
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  vec2 p = grown_corner(sa, sb, u_grow[solid * 6 + face], corner);
  bool at_b = corner == 1 || corner == 2;
  vec3 X;
  vec2 bc;
  if (plane_point(p, wa, wb, wc, X, bc)) {  // the triangle's plane, extended to this corner
    v_world = X;
    v_xy = xa + bc.x * (xb - xa) + bc.y * (xc - xa);
  } else {  // edge-on: the edge's end
    v_world = at_b ? wb : wa;
    v_xy = at_b ? xb : xa;
    // Along the face's border this is a silhouette meeting the border: the seed lies on the
    // border while the ray may meet the face inside it, where a fold rectangle does not reach
    // (a left-handed cylinder sector's rim, tests/unit/raster_newton_test.cpp).
    if (border) v_search_on_failure = 1;
  }
  float w = ORTHOGRAPHIC ? 1.0 : dot(v_world - u_eye, u_forward);
  gl_Position = vec4(p * w, 0.0, w);
}
