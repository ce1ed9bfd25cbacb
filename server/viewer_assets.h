#pragma once
// The viewer page's files (server/assets/), embedded at build time by tpps_embed_files.
#include <string_view>

namespace tpps::embedded {
/// Contents of server/assets/<file_name>, or empty when there is no such file.
std::string_view viewer(std::string_view file_name);
}  // namespace tpps::embedded
