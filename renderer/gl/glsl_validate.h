#pragma once
// Validates generated GLSL with glslang before the driver sees it, so a codegen bug is
// reported with the offending generated line instead of a driver-specific message.
#include <string>

namespace tpps::gl {

/// Throws tpps::InternalError "generated GLSL does not compile: <glslang message>" followed
/// by the offending source line. `fragment` selects the stage.
void validate_glsl(const std::string& source, bool fragment);

}  // namespace tpps::gl
