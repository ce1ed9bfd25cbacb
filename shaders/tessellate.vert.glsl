// tpps vertex program of the tessellate baseline, assembled as #version + the generated
// solids (solid_point) + face_param.glsl + raster_clip.glsl + this file. No vertex buffer:
// u_solid (raster_clip.glsl) is the solid, and gl_VertexID picks face (6), quad (N x N) and
// corner (two triangles per quad), so the mesh a user would export is evaluated from the same
// GLSL M(u, v, w) as the ray methods.

uniform int u_tessellation;  // N: quads per face side (the camera: raster_clip.glsl)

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
  v_solid = u_solid;
  v_face = face;
  v_world = solid_point(u_solid, v_uvw);
  gl_Position = clip_of(v_world);
}
