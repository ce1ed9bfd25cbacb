#pragma once
// The resume manifest of `tpps batch`: which outputs are complete, for which request.
// An entry is trusted only when the file on disk still has the recorded size and content
// hash, so a truncated, edited or foreign file is re-rendered.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace tpps::cli {

/// Hash of what determines an output: tpps version, output format and the canonical
/// request JSON (nlohmann keeps object keys sorted, so key order in the file is irrelevant).
std::string request_hash(const nlohmann::json& request, std::string_view format);

/// Hash of an output file's bytes.
std::string content_hash(std::string_view bytes);

struct ManifestEntry {
  std::string request_hash;
  std::uint64_t bytes = 0;
  std::string content_hash;
};

/// Output file name (relative to the output directory) -> entry.
class Manifest {
 public:
  void set(const std::string& output, ManifestEntry entry) { entries_[output] = std::move(entry); }
  const ManifestEntry* find(const std::string& output) const;
  void erase(const std::string& output) { entries_.erase(output); }
  std::size_t size() const { return entries_.size(); }

  /// True when `output` has an entry for `request_hash` and `file` (the bytes now on
  /// disk) matches its size and content hash.
  bool complete(const std::string& output, const std::string& request_hash, std::string_view file) const;

  nlohmann::json to_json() const;
  /// Merges the entries of a manifest file's JSON (unknown or malformed entries are skipped).
  void merge_json(const nlohmann::json& j);

 private:
  std::map<std::string, ManifestEntry> entries_;
};

/// Manifest file names in the output directory: ".tpps-manifest<shard suffix>.json".
inline constexpr std::string_view kManifestPrefix = ".tpps-manifest";

}  // namespace tpps::cli
