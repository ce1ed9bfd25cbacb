#pragma once
// The persistent program cache: linked GL programs kept on disk between processes, so a
// second `tpps render` of the same scene shape (a new server replica, a batch shard) does not
// pay the compile again. One file per program, named by a key over the program's sources and
// the GL driver that built it. No GL here: the driver (driver_programs.cpp) turns entries into
// programs; this file only reads, writes, checks and evicts files.
//
// Why our own cache on top of Mesa's: Mesa 22.3's shader cache (on by default) already skips
// its GLSL compile and link (~110 ms -> ~1 ms) and llvmpipe's LLVM code generation on a
// repeat, but the larger cost of a cold compile here is glslang's first parse (validation:
// 20-70 ms on a quiet 2-core machine, 300-600 ms on a loaded one), which no driver cache
// knows about. An entry says "these sources were validated" and, where the driver offers a
// program binary format (llvmpipe: one, GL_PROGRAM_BINARY_FORMAT_MESA, only while Mesa's
// disk cache is on; GPU drivers generally), holds the binary as well: loading it took
// 3.5 ms against 36-46 ms for a source compile that hit Mesa's cache. README "Program
// cache" has the measurements.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace tpps::gl {

/// The cache directory the environment asks for: TPPS_CACHE_DIR, else $XDG_CACHE_HOME/tpps,
/// else $HOME/.cache/tpps; empty (no disk cache) when TPPS_NO_DISK_CACHE is set to anything
/// but "0" or when neither variable gives a directory. `getenv` is injectable for tests.
std::string program_cache_dir_from_env(const std::function<const char*(const char*)>& getenv);
std::string program_cache_dir_from_env();

/// Once per process, before the first GL context (Mesa reads these when its screen is
/// created): with TPPS_CACHE_DIR set, Mesa's own shader cache moves to TPPS_CACHE_DIR/mesa
/// (bounded to 256 MiB), so one directory holds everything a warm start needs; with
/// TPPS_NO_DISK_CACHE, Mesa's cache is disabled too (tpps then writes no cache files).
/// MESA_SHADER_CACHE_DIR / _DISABLE / _MAX_SIZE set by the user are left as they are.
void configure_mesa_shader_cache();

/// 128 bits over everything that decides a program binary's validity.
struct ProgramKey {
  std::array<std::uint8_t, 16> bytes{};
  std::string hex() const;
  bool operator==(const ProgramKey& other) const { return bytes == other.bytes; }
};

/// The key of `parts` (each length-prefixed, so ("ab","c") and ("a","bc") differ).
ProgramKey program_key(const std::vector<std::string_view>& parts);

/// What an entry holds: a program binary (binary_format != 0), or (format 0, no bytes) only
/// the fact that the program's sources passed validation and linked.
struct ProgramEntry {
  std::uint32_t binary_format = 0;
  std::vector<unsigned char> binary;
};

/// Entries in one directory. Never throws: an unusable directory is a miss on every load
/// and a failed store. Safe between processes and threads: a store writes a temporary file
/// (O_EXCL) and renames it over the entry; readers see the old entry or the new one.
class DiskProgramCache {
 public:
  struct Limits {
    std::uint64_t max_bytes = 256ull << 20;  // all entries together
    std::size_t max_entries = 1024;
  };
  enum class Status { Hit, Miss, Bad };
  struct Lookup {
    Status status = Status::Miss;
    ProgramEntry entry;   // on a Hit
    std::string problem;  // on Bad: "truncated", "checksum mismatch", "wrong key", ...
  };

  explicit DiskProgramCache(std::string dir) : DiskProgramCache(std::move(dir), Limits{}) {}
  DiskProgramCache(std::string dir, Limits limits);

  /// Reads and checks the entry for `key` (magic, format version, key, length, checksums).
  /// A Bad entry is left for the next store() to replace. A Hit marks the entry as used
  /// (its time orders eviction).
  Lookup load(const ProgramKey& key) const;
  /// Writes the entry for `key` (replacing any), then evicts the least recently used
  /// entries beyond the limits. False when it could not be written.
  bool store(const ProgramKey& key, const ProgramEntry& entry);
  /// Removes least recently used entries until the limits hold, and temporary files a
  /// killed writer left behind (older than an hour).
  void evict();

  const std::string& dir() const { return dir_; }
  std::string path_of(const ProgramKey& key) const;  // DIR/<32 hex digits>.tpps-program

 private:
  std::string dir_;
  Limits limits_;
};

}  // namespace tpps::gl
