#pragma once
// Pure helpers of `tpps batch`: safe output names and shard selection (no I/O).
#include <cstddef>
#include <string>
#include <string_view>

namespace tpps::cli {

/// Turns a user-supplied output name into one plain file name inside the output directory:
/// path separators and "." / ".." components are flattened away, characters outside
/// [A-Za-z0-9._-] become '_', a leading '.' becomes '_' (no hidden files), a trailing
/// ".png"/".exr" is dropped (the format adds its own), at most 160 characters. Returns ""
/// when nothing usable is left (the caller picks a default name).
std::string sanitize_output_name(std::string_view name);

/// `--shard I/N`: this machine renders the jobs whose index ≡ I (mod N), 0 ≤ I < N.
struct Shard {
  std::size_t index = 0, count = 1;
  bool selects(std::size_t job_index) const { return job_index % count == index; }
  bool sharded() const { return count > 1; }
  /// "" when not sharded, else ".shard-I-of-N" (suffix of per-shard report/manifest files).
  std::string suffix() const;
};

/// Parses "I/N"; throws UserError("--shard", ...) on anything else.
Shard parse_shard(std::string_view text);

/// Turntable frame names: "<stem>-0007" (at least 4 digits, enough for `count`).
std::string frame_name(std::string_view stem, std::size_t frame, std::size_t count);

}  // namespace tpps::cli
