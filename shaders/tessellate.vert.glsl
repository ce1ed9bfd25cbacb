// tpps vertex program of the tessellate baseline, assembled as #version + the generated
// solids (solid_point) + face_param.glsl + this file. No vertex buffer: instance = solid,
// and gl_VertexID picks face (6), quad (N x N) and corner (two triangles per quad), so the
// mesh a user would export is evaluated from the same GLSL M(u, v, w) as the ray methods.

uniform int u_tessellation;  // N: quads per face side
uniform vec3 u_eye;          // camera, as in prelude.glsl
uniform vec3 u_forward;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_extent;

out vec3 v_world;     // M at this vertex (origin-shifted world space), interpolated on the triangle
out vec3 v_uvw;       // (u, v, w) of the vertex
flat out int v_solid;
flat out int v_face;

const ivec2 QUAD_CORNERS[6] = ivec2[](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));

void main() {
  int n = u_tessellation;
  int per_face = 6 * n * n;
  int face = gl_VertexID / per_face;
  int k = gl_VertexID - face * per_face;
  int quad = k / 6;
  ivec2 grid = ivec2(quad % n, quad / n) + QUAD_CORNERS[k % 6];
  v_uvw = face_uvw(face, vec2(grid) / float(n));
  v_solid = gl_InstanceID;
  v_face = face;
  v_world = solid_point(gl_InstanceID, v_uvw);
  // The clip space of the pixel rays (api.md "Pixel rays"): x and y are the image-plane
  // coordinates over their half extents, w the distance along the view axis (1 when
  // orthographic). z stays 0 because the fragment stage writes the ray parameter t as the
  // depth; -w <= 0 <= w then clips exactly what lies behind the eye.
  vec3 rel = v_world - u_eye;
  float w = ORTHOGRAPHIC ? 1.0 : dot(rel, u_forward);
  gl_Position = vec4(dot(rel, u_right) / u_extent.x, dot(rel, u_up) / u_extent.y, 0.0, w);
}
