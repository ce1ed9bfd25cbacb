// tpps vertex program of raster-newton, assembled as #version + the generated solids
// (solid_point) + face_param.glsl + this file. Like tessellate.vert.glsl there is no vertex
// buffer: instance = solid, gl_VertexID picks face (6), quad (N x N) and one of the quad's
// 36 vertices: its two triangles (6), then five strips of two triangles each (30) that grow
// the tessellation so it covers every pixel whose ray meets the true face (api.md,
// "raster-newton"):
//   the chord triangle T of a quad differs from the face patch over it by at most ε (the
//   chord bound, renderer/plan/raster_growth.cpp), so the pixel of a point X of the patch lies
//   within u_grow (NDC half widths, ε projected plus one pixel) of the projection of T. The
//   union of a face's projected triangles only needs growing where it ends: along the face's
//   border and along fold edges (the two triangles of the edge project to the same side of
//   it: a silhouette of the mesh). Each such edge gets a rectangle around it, grown by
//   u_grow; every other strip is drawn with zero area (the rasterizer drops it).
// Strips of quad (x, y): 0 its bottom edge, 1 its left edge, 2 its diagonal, 3 its top edge
// (last row only), 4 its right edge (last column only), so each edge is drawn once.

uniform int u_tessellation;  // N: quads per face side
uniform vec3 u_eye;          // camera, as in prelude.glsl
uniform vec3 u_forward;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_extent;
uniform vec2 u_grow[NUM_SOLIDS * 6];  // per solid and face: how far to grow, NDC x and y

out vec3 v_world;  // a point near M (chord or border point), interpolated: gives the seed's t
out vec2 v_xy;     // the face parameters (x, y) there: the seed's (x, y)
flat out int v_solid;
flat out int v_face;

const int kVerticesPerQuad = 36;
const ivec2 QUAD_CORNERS[6] = ivec2[](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));
const int RECT_CORNERS[6] = int[](0, 1, 2, 0, 2, 3);  // two triangles over corners 0..3

// The clip space of the pixel rays (api.md "Pixel rays"), as in tessellate.vert.glsl: x and y
// are the image-plane coordinates over their half extents, w the distance along the view
// axis (1 when orthographic); z stays 0 (the fragment stage writes t as the depth).
vec4 clip_of(vec3 world) {
  vec3 rel = world - u_eye;
  float w = ORTHOGRAPHIC ? 1.0 : dot(rel, u_forward);
  return vec4(dot(rel, u_right) / u_extent.x, dot(rel, u_up) / u_extent.y, 0.0, w);
}

vec2 ndc_of(vec4 clip) { return clip.xy / clip.w; }

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Support of the box [-g.x, g.x] x [-g.y, g.y] along the unit direction d.
float box_support(vec2 g, vec2 d) { return g.x * abs(d.x) + g.y * abs(d.y); }

void main() {
  int n = u_tessellation;
  int per_face = kVerticesPerQuad * n * n;
  int face = gl_VertexID / per_face;
  int k = gl_VertexID - face * per_face;
  int quad = k / kVerticesPerQuad;
  int j = k - quad * kVerticesPerQuad;
  ivec2 q = ivec2(quad % n, quad / n);
  int solid = gl_InstanceID;
  v_solid = solid;
  v_face = face;
  float h = 1.0 / float(n);
  if (j < 6) {  // the quad's two chord triangles
    v_xy = vec2(q + QUAD_CORNERS[j]) * h;
    v_world = solid_point(solid, face_uvw(face, v_xy));
    gl_Position = clip_of(v_world);
    return;
  }
  int strip = (j - 6) / 6;
  int corner = RECT_CORNERS[(j - 6) % 6];
  // The edge a-b and the third corners o1, o2 of the triangles on either side of it (o2 is
  // missing on the face border).
  ivec2 a, b, o1, o2;
  bool border;
  if (strip == 0) {
    a = q; b = q + ivec2(1, 0); o1 = q + ivec2(1, 1); o2 = q + ivec2(0, -1); border = q.y == 0;
  } else if (strip == 1) {
    a = q; b = q + ivec2(0, 1); o1 = q + ivec2(1, 1); o2 = q + ivec2(-1, 0); border = q.x == 0;
  } else if (strip == 2) {
    a = q; b = q + ivec2(1, 1); o1 = q + ivec2(1, 0); o2 = q + ivec2(0, 1); border = false;
  } else if (strip == 3) {
    a = q + ivec2(0, 1); b = q + ivec2(1, 1); o1 = q; o2 = o1; border = true;
  } else {
    a = q + ivec2(1, 0); b = q + ivec2(1, 1); o1 = q; o2 = o1; border = true;
  }
  if ((strip == 3 && q.y != n - 1) || (strip == 4 && q.x != n - 1)) {  // an inner edge, drawn by its other quad
    v_xy = vec2(0.0);
    v_world = vec3(0.0);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  vec2 xa = vec2(a) * h, xb = vec2(b) * h;
  vec3 wa = solid_point(solid, face_uvw(face, xa));
  vec3 wb = solid_point(solid, face_uvw(face, xb));
  vec4 ca = clip_of(wa), cb = clip_of(wb);
  vec2 sa = ndc_of(ca), sb = ndc_of(cb);
  bool grow = border;
  if (!border) {
    vec2 s1 = ndc_of(clip_of(solid_point(solid, face_uvw(face, vec2(o1) * h))));
    vec2 s2 = ndc_of(clip_of(solid_point(solid, face_uvw(face, vec2(o2) * h))));
    // A fold when both third corners lie on one side of the edge; a zero (a degenerate
    // triangle, e.g. at a pole) counts as one too.
    grow = cross2(sb - sa, s1 - sa) * cross2(sb - sa, s2 - sa) >= 0.0;
  }
  bool at_b = corner == 1 || corner == 2;
  v_xy = at_b ? xb : xa;
  v_world = at_b ? wb : wa;
  if (!grow) {
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  vec2 g = u_grow[solid * 6 + face];
  vec2 d = sb - sa;
  d = dot(d, d) > 0.0 ? normalize(d) : vec2(1.0, 0.0);  // a collapsed edge: a box around the point
  vec2 across = vec2(-d.y, d.x);
  float along_ext = box_support(g, d), across_ext = box_support(g, across);
  vec2 p = at_b ? sb + d * along_ext : sa - d * along_ext;
  p += across * (corner >= 2 ? across_ext : -across_ext);
  float w = at_b ? cb.w : ca.w;
  gl_Position = vec4(p * w, 0.0, w);
}
