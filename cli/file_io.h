#pragma once
// Files the CLI reads and writes, safe against hostile inputs and a hostile output directory:
// inputs are size-capped regular files (or stdin), outputs appear atomically and a planted
// symlink is never followed.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tpps::cli {

/// The largest scene, request, JSONL line or manifest the CLI reads (api.md, CLI): far above
/// any real scene, small enough that a hostile input cannot exhaust memory.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

/// A failure of the file system while writing output (disk full, read-only, permission
/// denied, file size limit): the environment, not the input. The CLI exits 1 for it.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// The machine-readable kind used in batch reports.
  static const char* kind() { return "io_error"; }
};

/// Reads a whole file (following symlinks), or stdin for "-", at most `max_bytes`.
/// Throws UserError("", ..., "bad_input") when it cannot be opened, is not a regular file
/// (directory, device, FIFO; stdin may be anything) or is larger than `max_bytes`; the
/// check is made on the opened descriptor, so the file cannot be swapped in between.
std::string read_input(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

/// Calls `line(number, text)` for each line of the regular file `path` (numbers from 1, the
/// newline removed). A line longer than `max_line_bytes` is passed as nullptr and skipped
/// to its end, so it costs one job, not the memory. Throws UserError as read_input does
/// when the file cannot be opened, is not a regular file, or a read fails.
void for_each_line(const std::string& path, std::size_t max_line_bytes,
                   const std::function<void(std::size_t number, const std::string* text)>& line);

/// Writes bytes to `path` through a new temporary file in the same directory (created with
/// O_EXCL|O_NOFOLLOW, so nothing planted there is followed), fsync'd, renamed over `path`,
/// and the directory fsync'd: a reader sees the old file or the whole new one. On failure
/// the temporary is removed and `path` is untouched. An existing `path` must be a regular
/// file or a symlink (which is replaced, not followed).
/// Throws UserError("", ..., "bad_output") for a path that cannot name a file (missing
/// directory, not a directory, not a regular file) and IoError (naming the file and the
/// system's reason) for a failing file system.
void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes);

/// write_file_atomic with the temporary names given by `candidate(attempt)` (attempt 0, 1, ...
/// up to a limit; a name taken by anything is skipped). For tests; the default candidates
/// are "NAME.tmp.<pid>", then "NAME.tmp.<pid>.<random>".
void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes,
                       const std::function<std::string(int attempt)>& candidate);

/// Writes bytes to standard output (`-o -`) in full, unbuffered, so nothing else the process
/// prints can interleave with a binary image. Throws IoError("cannot write to stdout: ...")
/// when the write fails (a closed pipe, with SIGPIPE ignored; a full disk behind a redirect).
void write_stdout(const std::vector<unsigned char>& bytes);

}  // namespace tpps::cli
