#pragma once
// Internals of the curvilinear reference (curved_reference.h): the solid evaluator, the
// bounded 3×3 Newton/LM solver, the per-face root finders and the inside test.
#include <array>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "renderer/reference/curved_reference.h"
#include "renderer/reference/solve3.h"
#include "renderer/reference/tape.h"
#include "renderer/scene/scene.h"

namespace tpps::reference::detail {

inline constexpr double kResidualTol = 1e-11;  // root residual, relative to scale
inline constexpr double kInsideTol = 1e-9;     // inside-test residual, relative to scale
inline constexpr double kMergeTol = 1e-9;      // roots closer than this (world, × scale) merge
inline constexpr double kRangeTol = 1e-9;      // parameters / t accepted this far outside [0,1]

/// (u, v, w) of face `face` (0..5) at free parameters (x, y): u=const: (v, w); v=const:
/// (u, w); w=const: (u, v).
inline glm::dvec3 face_uvw(int face, double x, double y) {
  const double c = face & 1;
  return face < 2 ? glm::dvec3(c, x, y) : face < 4 ? glm::dvec3(x, c, y) : glm::dvec3(x, y, c);
}
/// Indices in (u, v, w) of a face's free parameters x and y.
inline void face_axes(int face, int& ax, int& ay) {
  ax = face < 2 ? 1 : 0;
  ay = face < 4 ? 2 : 1;
}

/// M, its first and (on request) second derivatives, from the weights' symbolic derivatives
/// compiled into flat tapes (tape.h). Thread-safe (scratch registers are thread_local).
class SolidEval {
 public:
  explicit SolidEval(const Solid& solid);
  glm::dvec3 point(const glm::dvec3& uvw) const;
  /// M and the Jacobian columns ∂M/∂u, ∂M/∂v, ∂M/∂w (at least those with need[i]).
  glm::dvec3 point_jacobian(const glm::dvec3& uvw, glm::dvec3 (&d)[3], const bool (&need)[3]) const;
  /// ∂²M/∂a² at uvw (a = 0, 1, 2).
  glm::dvec3 second(const glm::dvec3& uvw, int a) const;
  const Solid& solid() const { return solid_; }

 private:
  struct Compiled {
    Tape tape;
    std::vector<int> value;                // slot of weight i (-1: not on this tape)
    std::vector<std::array<int, 3>> d;     // slots of the derivatives of weight i (-1: none)
  };
  void build(Compiled& c, bool values, const bool (&first)[3], const bool (&second)[3]);
  glm::dvec3 sum(const std::vector<double>& regs, const std::vector<int>& slots) const;
  const Solid& solid_;
  Compiled point_;
  Compiled jacobian_[4];  // need = (v,w), (u,w), (u,v), (u,v,w)
  Compiled second_[3];
};

/// A root of one face: parameters, t, the world point.
struct Root {
  int face = -1;
  double x = 0.0, y = 0.0, t = 0.0;
  double residual = 0.0;
};

/// Per-solid, segment-independent data of the six faces.
class FaceSet {
 public:
  FaceSet(const SolidEval& eval, const ReferenceOptions& options, double scale);
  /// All roots of the segment with every face (deduplicated per face, unsorted).
  void roots(const Segment& s, double scale, std::vector<Root>& out, int& iterations) const;
  bool bilinear(int face) const { return kind_[face] == Kind::Bilinear; }
  bool degenerate(int face) const { return kind_[face] == Kind::Degenerate; }
  /// Unit normal of the face at (x, y) (∂M/∂x × ∂M/∂y), zero where it vanishes.
  glm::dvec3 normal(int face, double x, double y) const;

 private:
  enum class Kind { Degenerate, Bilinear, General };
  struct Cell {
    glm::dvec3 lo, hi;
  };
  struct General {
    int n = 0;                 // cells per side
    std::vector<Cell> cells;   // n × n, index i + n·j (x index i, y index j)
    std::vector<Cell> blocks;  // unions of kBlock × kBlock cells
    int nb = 0;                // blocks per side
  };
  bool newton_face(int face, const Segment& s, double x0, double y0, double tol, Root& root,
                   int& iterations) const;
  void bilinear_roots(int face, const Segment& s, double scale, std::vector<Root>& out,
                      int& iterations) const;
  void general_roots(int face, const Segment& s, double scale, std::vector<Root>& out,
                     int& iterations) const;

  const SolidEval& eval_;
  Kind kind_[6] = {};
  glm::dvec3 corner_[6][4] = {};  // F(0,0), F(1,0), F(0,1), F(1,1)
  General general_[6];
};

/// Inside test: is X = M(u,v,w) for some (u,v,w) ∈ [0,1]³?
class InsideTest {
 public:
  InsideTest(const SolidEval& eval, double scale);
  bool inside(const glm::dvec3& x, glm::dvec3* uvw = nullptr) const;

 private:
  bool solve_from(const glm::dvec3& x, const glm::dvec3& seed, glm::dvec3& uvw) const;
  const SolidEval& eval_;
  double scale_;
  bool convex_faceted_ = false;         // then the face planes decide
  std::vector<glm::dvec4> planes_;      // outward unit normal, offset
  glm::dvec3 lo_{0.0}, hi_{0.0};    // sampled bounds, grown
  std::vector<glm::dvec3> params_;  // 9³ parameter samples
  std::vector<glm::dvec3> points_;  // and their images
};

/// Scale of a solid: max(diameter of sampled bounds, max |coordinate| of its points).
double solid_scale(const Solid& solid);

}  // namespace tpps::reference::detail

