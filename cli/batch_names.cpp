#include "cli/batch_names.h"

#include <charconv>
#include <vector>

#include "renderer/core/error.h"

namespace tpps::cli {

namespace {
bool safe_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-';
}
bool ends_with_ci(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    char c = s[s.size() - suffix.size() + i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != suffix[i]) return false;
  }
  return true;
}
}  // namespace

std::string sanitize_output_name(std::string_view name) {
  // Split on both separators; drop empty, "." and ".." components.
  std::vector<std::string> parts;
  std::string current;
  auto flush = [&] {
    if (!current.empty() && current != "." && current != "..") parts.push_back(current);
    current.clear();
  };
  for (char c : name) {
    if (c == '/' || c == '\\') flush();
    else current += c;
  }
  flush();
  std::string out;
  for (const std::string& p : parts) {
    if (!out.empty()) out += '_';
    for (char c : p) out += safe_char(c) ? c : '_';
  }
  for (std::string_view ext : {".png", ".exr"})
    if (ends_with_ci(out, ext)) out.resize(out.size() - ext.size());
  while (!out.empty() && (out.back() == '.' || out.back() == ' ')) out.pop_back();
  if (!out.empty() && out.front() == '.') out.front() = '_';
  if (out.size() > 160) out.resize(160);
  // A name of only dots and underscores says nothing: let the caller choose.
  if (out.find_first_not_of("._") == std::string::npos) return "";
  return out;
}

std::string Shard::suffix() const {
  if (!sharded()) return "";
  return ".shard-" + std::to_string(index) + "-of-" + std::to_string(count);
}

Shard parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  auto bad = [&] {
    return UserError("--shard", "expected I/N with 0 <= I < N (e.g. 0/4), got '" + std::string(text) + "'",
                     "bad_input");
  };
  if (slash == std::string_view::npos) throw bad();
  auto parse = [&](std::string_view s, std::size_t& v) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
  };
  Shard shard;
  if (!parse(text.substr(0, slash), shard.index) || !parse(text.substr(slash + 1), shard.count)) throw bad();
  if (shard.count == 0 || shard.index >= shard.count) throw bad();
  return shard;
}

std::string frame_name(std::string_view stem, std::size_t frame, std::size_t count) {
  std::size_t digits = 4;
  for (std::size_t n = count > 0 ? count - 1 : 0; n >= 10000; n /= 10) ++digits;
  std::string number = std::to_string(frame);
  if (number.size() < digits) number.insert(0, digits - number.size(), '0');
  return std::string(stem) + "-" + number;
}

}  // namespace tpps::cli
