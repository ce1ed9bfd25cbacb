// tpps: the parameter faces of a solid, shared by the fragment methods and the tessellating
// vertex stage. Face 0..5 = u=0, u=1, v=0, v=1, w=0, w=1.

// The (u, v, w) of face `face` at free parameters xy (u=const: x=v, y=w; v=const: x=u, y=w;
// w=const: x=u, y=v), as in the paper.
vec3 face_uvw(int face, vec2 xy) {
  float c = float(face & 1);
  if (face < 2) return vec3(c, xy.x, xy.y);
  if (face < 4) return vec3(xy.x, c, xy.y);
  return vec3(xy.x, xy.y, c);
}

// The free parameters of face `face` at (u, v, w): face_uvw's inverse on the face.
vec2 face_xy(int face, vec3 uvw) { return face < 2 ? uvw.yz : face < 4 ? uvw.xz : uvw.xy; }

