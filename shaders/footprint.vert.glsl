#version 450 core
// The triangles over the pixels to shade; the fragment program does all the work. Either one
// triangle over the whole viewport, or the plan's screen footprint: a convex polygon drawn as
// a triangle fan (renderer/screen_footprint.h), outside which no segment meets a solid.
uniform int u_footprint_count;  // corners of the polygon; 0: the whole viewport
uniform vec2 u_footprint[32];   // normalized device coordinates (ScreenFootprint::kMaxFootprintCorners)

void main() {
  if (u_footprint_count == 0) {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
    return;
  }
  int corner = gl_VertexID % 3;
  int index = corner == 0 ? 0 : gl_VertexID / 3 + corner;  // fan: (0, k + 1, k + 2) for triangle k
  gl_Position = vec4(u_footprint[index], 0.0, 1.0);
}
