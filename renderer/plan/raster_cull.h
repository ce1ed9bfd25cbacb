#pragma once
// Which chord triangles raster-newton may skip in each depth pass (shaders/raster_newton.vert.glsl
// reads them as u_cull): where every pixel ray starts outside a solid, the entry pass keeps a
// root where the ray enters it, so a patch of a face where every ray from the eye leaves it
// holds no entry; where every ray ends outside, the exit pass likewise skips patches where every
// ray enters. On a closed solid about half of the surface faces away in each pass, and its
// fragments would each run a polish that loses.
#include <vector>

#include "renderer/core/stop_token.h"
#include "renderer/resolve/resolved_scene.h"

namespace tpps {

/// Cells per face side of the masks (the vertex program is generated with it). The vertex
/// stage skips a quad of its N × N grid when every cell that the quad or a quad next to it
/// overlaps is marked.
inline constexpr int kCullCells = 8;

/// 4 ints per face, 6 faces per solid, in scene order. Bit (j·kCullCells + i) mod 32 of int
/// (j·kCullCells + i) / 32 marks cell (i, j) of the face (i along its x) for the entry pass,
/// ints 2 and 3 the same for the exit pass. A cell is marked when, on each of its patches
/// (face_patches.h), the certified enclosures prove that
///   side  = (M_x × M_y) · M_in  (M_in: the derivative along the face's fixed parameter, signed
///           into the solid; by more than 1e-6 of the bound on the product of the lengths) and
///   along = (M_x × M_y) · (M − eye)  (orthographic: · forward; by more than 1e-4 of that
///           bound, far beyond the float32 rounding of the pixel rays)
/// keep one sign each: a ray crossing there enters where the signs agree and leaves where they
/// differ (solve_face.glsl, crossing_direction). Off a border where M_x × M_y or M_in vanishes
/// (an axis, a pole), their derivatives across it stand in for them (PatchEnclosure::side). The entry pass's cells are marked only where
/// the solid's bounds lie beyond the eye's plane, the exit pass's only where they lie nearer
/// than the far end of the pixel rays (auto's raster_newton_fits; an explicit request may break
/// either). Nothing is marked for a solid drawn as its hull, and none where an enclosure is not
/// finite or holds 0 (a collapsed face, a silhouette, the centre where both vanish).
std::vector<int> raster_cull_masks(const ResolvedScene& resolved, const gl::StopToken& stop = {});

}  // namespace tpps
