#pragma once
// Generated GLSL: exactly the solids and the method a scene uses, nothing numeric baked in
// (points and colours are uniforms), so moving the camera or a point never recompiles.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer/scene.h"

namespace tpps {

/// The generated part of a program: one function per solid, dispatch, counts.
/// Only structure (weight expressions, point counts) enters the text.
std::string generate_solids_glsl(const std::vector<Solid>& solids);

/// The complete fragment program: prelude + solids + method + main, from shaders/*.glsl.
std::string assemble_fragment_program(const std::vector<Solid>& solids, Method method);

/// The vertex program (a full-viewport triangle).
std::string vertex_program();

/// 64-bit FNV-1a of a program's source: the program-cache key.
std::uint64_t source_hash(const std::string& source);

}  // namespace tpps
