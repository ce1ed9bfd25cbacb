#include "renderer/scene/presets.h"

namespace tpps {

const std::vector<Preset>& presets() {
  static const std::vector<Preset> table = {
      {"tetrahedron", {"A", "B", "C", "D"},
       {"u*v*(1-w)", "(1-v)*(1-w)", "(1-u)*v*(1-w)", "w"}, "A, B, C, D"},
      {"prism", {"A", "B", "C", "D"}, {"u*v-w", "1-v", "(1-u)*v", "w"},
       "A, B, C, D, B+D-A, C+D-A"},
      {"pyramid", {"A", "B", "C", "D"}, {"(1-u-v)*(1-w)", "u*(1-w)", "v*(1-w)", "w"},
       "A, B, B+C-A, C (base), D (apex)"},
      {"parallelepiped", {"A", "B", "C", "D"}, {"1-u-v-w", "u", "v", "w"},
       "A + edges AB, AC, AD"},
      {"hexahedron", {"A", "B", "C", "D", "E", "F", "G", "H"},
       {"(1-u)*(1-v)*(1-w)", "u*(1-v)*(1-w)", "u*v*(1-w)", "(1-u)*v*(1-w)", "(1-u)*(1-v)*w",
        "u*(1-v)*w", "u*v*w", "(1-u)*v*w"},
       "A..H: the trilinear brick (FEM); bottom A B C D (w=0), top E F G H (w=1); faces are bilinear patches"},
  };
  return table;
}

const Preset* find_preset(std::string_view name) {
  for (const Preset& p : presets())
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace tpps
