#include "cli/batch_manifest.h"

#include "renderer/core/hash.h"

#include <cstdio>

namespace tpps::cli {

std::string request_hash(const nlohmann::json& request, std::string_view format) {
  std::string key = std::string("tpps ") + TPPS_VERSION + "\n" + std::string(format) + "\n" + request.dump();
  return hex64(fnv1a64(key));
}

std::string content_hash(std::string_view bytes) { return hex64(fnv1a64(bytes)); }

const ManifestEntry* Manifest::find(const std::string& output) const {
  auto it = entries_.find(output);
  return it == entries_.end() ? nullptr : &it->second;
}

bool Manifest::complete(const std::string& output, const std::string& hash, std::string_view file) const {
  const ManifestEntry* e = find(output);
  return e && e->request_hash == hash && e->bytes == file.size() && e->content_hash == content_hash(file);
}

nlohmann::json Manifest::to_json() const {
  nlohmann::json entries = nlohmann::json::object();
  for (const auto& [name, e] : entries_)
    entries[name] = {{"request_hash", e.request_hash}, {"bytes", e.bytes}, {"content_hash", e.content_hash}};
  return {{"tpps_manifest", 1}, {"entries", std::move(entries)}};
}

void Manifest::merge_json(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("entries") || !j["entries"].is_object()) return;
  for (const auto& [name, e] : j["entries"].items()) {
    if (!e.is_object()) continue;
    const auto rh = e.find("request_hash"), by = e.find("bytes"), ch = e.find("content_hash");
    if (rh == e.end() || by == e.end() || ch == e.end() || !rh->is_string() || !by->is_number_unsigned() ||
        !ch->is_string())
      continue;
    entries_[name] = {rh->get<std::string>(), by->get<std::uint64_t>(), ch->get<std::string>()};
  }
}

}  // namespace tpps::cli
