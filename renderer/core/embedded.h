#pragma once
// Files embedded at build time (cmake/EmbedFiles.cmake).
#include <string_view>

namespace tpps::embedded {
/// Contents of shaders/<file_name>, or empty when there is no such file.
std::string_view shaders(std::string_view file_name);
}  // namespace tpps::embedded
