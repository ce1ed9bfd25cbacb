#include "renderer/gl/program_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <system_error>

#include "renderer/core/hash.h"

namespace tpps::gl {

namespace fs = std::filesystem;

// --- Where ----------------------------------------------------------------------------

namespace {
const char* non_empty(const char* value) { return value != nullptr && *value != '\0' ? value : nullptr; }
bool disabled(const char* value) { return non_empty(value) && std::string_view(value) != "0"; }
}  // namespace

std::string program_cache_dir_from_env(const std::function<const char*(const char*)>& getenv) {
  if (disabled(getenv("TPPS_NO_DISK_CACHE"))) return {};
  if (const char* dir = non_empty(getenv("TPPS_CACHE_DIR"))) return dir;
  if (const char* xdg = non_empty(getenv("XDG_CACHE_HOME")); xdg && xdg[0] == '/')  // XDG: relative = unset
    return std::string(xdg) + "/tpps";
  if (const char* home = non_empty(getenv("HOME"))) return std::string(home) + "/.cache/tpps";
  return {};
}

std::string program_cache_dir_from_env() {
  return program_cache_dir_from_env([](const char* name) { return std::getenv(name); });
}

void configure_mesa_shader_cache() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Only names the user left unset; setenv(..., 0) never overwrites.
    if (disabled(std::getenv("TPPS_NO_DISK_CACHE"))) {
      setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    } else if (const char* dir = non_empty(std::getenv("TPPS_CACHE_DIR"))) {
      const std::string mesa = std::string(dir) + "/mesa";
      std::error_code ec;
      fs::create_directories(mesa, ec);  // Mesa creates only the last level (and else disables itself)
      setenv("MESA_SHADER_CACHE_DIR", mesa.c_str(), 0);
      setenv("MESA_SHADER_CACHE_MAX_SIZE", "256M", 0);
    }
  });
}

// --- Keys and checksums ----------------------------------------------------------------

ProgramKey program_key(const std::vector<std::string_view>& parts) {
  const std::array<std::uint64_t, 2> d = digest128(parts);
  ProgramKey key;
  std::memcpy(key.bytes.data(), &d[0], 8);
  std::memcpy(key.bytes.data() + 8, &d[1], 8);
  return key;
}

std::string ProgramKey::hex() const {
  static const char digits[] = "0123456789abcdef";
  std::string out;
  for (std::uint8_t byte : bytes) {
    out += digits[byte >> 4];
    out += digits[byte & 15];
  }
  return out;
}

// --- The file ----------------------------------------------------------------------------

namespace {
// 64 bytes, native byte order (entries never travel between machines: the key holds the
// GL renderer; a foreign file fails the version or checksum check like any corrupt one).
struct Header {
  char magic[8];                   // "TPPSPROG"
  std::uint32_t format_version;    // kFormatVersion
  std::uint32_t header_bytes;      // sizeof(Header)
  std::uint8_t key[16];            // ProgramKey
  std::uint32_t binary_format;     // GLenum, 0: validated only
  std::uint32_t reserved;          // 0
  std::uint64_t payload_bytes;     // what follows the header
  std::uint64_t payload_checksum;  // FNV-1a of the payload
  std::uint64_t header_checksum;   // FNV-1a of everything above
};
static_assert(sizeof(Header) == 64);
constexpr char kMagic[8] = {'T', 'P', 'P', 'S', 'P', 'R', 'O', 'G'};
constexpr std::uint32_t kFormatVersion = 1;
constexpr std::uint64_t kMaxEntryBytes = 256ull << 20;  // never read more than this
constexpr const char* kSuffix = ".tpps-program";
constexpr const char* kTempPrefix = ".tmp-";

std::uint64_t header_checksum(const Header& h) { return fnv1a64(&h, offsetof(Header, header_checksum)); }

bool write_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) {
  auto* p = static_cast<unsigned char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

DiskProgramCache::DiskProgramCache(std::string dir, Limits limits) : dir_(std::move(dir)), limits_(limits) {}

std::string DiskProgramCache::path_of(const ProgramKey& key) const { return dir_ + "/" + key.hex() + kSuffix; }

DiskProgramCache::Lookup DiskProgramCache::load(const ProgramKey& key) const {
  Lookup out;
  const std::string path = path_of(key);
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) return out;  // Miss (absent, or the directory is unusable)
  auto bad = [&](const char* problem) {
    out.status = Status::Bad;
    out.problem = problem;
    return out;
  };
  struct stat st {};
  if (::fstat(file.fd, &st) != 0 || !S_ISREG(st.st_mode)) return bad("not a regular file");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size < sizeof(Header)) return bad("truncated header");
  if (size > kMaxEntryBytes) return bad("larger than any entry");
  Header h{};
  if (!read_all(file.fd, &h, sizeof h)) return bad("truncated header");
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0) return bad("not a tpps program cache entry");
  if (h.format_version != kFormatVersion) return bad("another entry format version");
  if (h.header_checksum != header_checksum(h) || h.header_bytes != sizeof(Header)) return bad("header checksum mismatch");
  if (std::memcmp(h.key, key.bytes.data(), sizeof h.key) != 0) return bad("wrong key");
  if (h.payload_bytes != size - sizeof(Header)) return bad("truncated payload");
  if (h.binary_format == 0 && h.payload_bytes != 0) return bad("payload without a binary format");
  out.entry.binary_format = h.binary_format;
  out.entry.binary.resize(h.payload_bytes);
  if (!read_all(file.fd, out.entry.binary.data(), out.entry.binary.size())) return bad("truncated payload");
  if (fnv1a64(out.entry.binary.data(), out.entry.binary.size()) != h.payload_checksum) {
    out.entry = {};
    return bad("payload checksum mismatch");
  }
  ::futimens(file.fd, nullptr);  // used now (eviction order); a read-only cache still serves
  out.status = Status::Hit;
  return out;
}

bool DiskProgramCache::store(const ProgramKey& key, const ProgramEntry& entry) {
  if (dir_.empty()) return false;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format_version = kFormatVersion;
  h.header_bytes = sizeof(Header);
  std::memcpy(h.key, key.bytes.data(), sizeof h.key);
  h.binary_format = entry.binary.empty() ? 0 : entry.binary_format;
  h.payload_bytes = h.binary_format ? entry.binary.size() : 0;
  h.payload_checksum = fnv1a64(entry.binary.data(), h.payload_bytes);
  h.header_checksum = header_checksum(h);

  // A name no other writer (thread or process) can hold at the same time; O_EXCL makes sure.
  static std::atomic<unsigned> counter{0};
  const std::string temp = dir_ + "/" + kTempPrefix + key.hex() + "-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter.fetch_add(1));
  Fd file{::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644)};
  if (file.fd < 0) return false;
  // No fsync: after a crash a half-written entry fails its checksums and is rewritten.
  const bool written = write_all(file.fd, &h, sizeof h) && write_all(file.fd, entry.binary.data(), h.payload_bytes);
  const bool closed = ::close(file.fd) == 0;
  file.fd = -1;
  if (!written || !closed || ::rename(temp.c_str(), path_of(key).c_str()) != 0) {
    ::unlink(temp.c_str());
    return false;
  }
  evict();
  return true;
}

void DiskProgramCache::evict() {
  struct Found {
    fs::path path;
    std::uint64_t bytes;
    std::int64_t used_ns;
  };
  std::vector<Found> entries;
  std::uint64_t total = 0;
  const auto now = std::chrono::system_clock::now();
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    const std::int64_t mtime_ns = std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    if (name.rfind(kTempPrefix, 0) == 0) {  // a writer killed between open and rename
      const std::int64_t now_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
      if (now_ns - mtime_ns > 3600ll * 1000000000) ::unlink(it->path().c_str());
      continue;
    }
    if (name.size() < std::strlen(kSuffix) || name.compare(name.size() - std::strlen(kSuffix), std::string::npos, kSuffix) != 0)
      continue;  // not ours (Mesa's cache may live in a subdirectory here)
    entries.push_back({it->path(), static_cast<std::uint64_t>(st.st_size), mtime_ns});
    total += static_cast<std::uint64_t>(st.st_size);
  }
  if (total <= limits_.max_bytes && entries.size() <= limits_.max_entries) return;
  std::sort(entries.begin(), entries.end(), [](const Found& x, const Found& y) { return x.used_ns < y.used_ns; });
  std::size_t count = entries.size();
  for (const Found& e : entries) {
    if (total <= limits_.max_bytes && count <= limits_.max_entries) break;
    ::unlink(e.path.c_str());  // another process may have removed it already: fine
    total -= e.bytes;
    --count;
  }
}

}  // namespace tpps::gl
