#include "cli/file_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "renderer/core/error.h"

namespace tpps::cli {

namespace {
constexpr int kMaxTempAttempts = 64;

// Closes the descriptor it owns.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

std::string mib(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1 << 20));
  return buf;
}

std::string too_large(const std::string& what, std::size_t max_bytes) {
  return "cannot read " + what + ": larger than the limit of " + mib(max_bytes) + " (" + std::to_string(max_bytes) +
         " bytes)";
}

const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Reads `fd` to its end, refusing more than `max_bytes`.
std::string read_limited(int fd, const std::string& what, std::size_t max_bytes, std::size_t expected) {
  std::string data;
  data.reserve(std::min(expected, max_bytes) + 1);
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n == 0) return data;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw UserError("", "cannot read " + what + ": " + std::strerror(errno), "bad_input");
    }
    if (data.size() + static_cast<std::size_t>(n) > max_bytes) throw UserError("", too_large(what, max_bytes), "bad_input");
    data.append(chunk, static_cast<std::size_t>(n));
  }
}

// The error for a failed write of `path`: a path that cannot name a file is the user's to
// fix (exit 2); anything else is the file system failing (exit 1).
[[noreturn]] void throw_output_error(const std::string& path, int err) {
  const std::string message = "cannot write '" + path + "': " + std::strerror(err);
  switch (err) {
    case ENOENT:
    case ENOTDIR:
    case EISDIR:
    case ENAMETOOLONG:
    case ELOOP:
      throw UserError("", message, "bad_output");
    default:
      throw IoError(message);
  }
}

std::string default_candidate(const std::string& base, int attempt) {
  // At most 200 bytes of the name, so the suffixes stay within NAME_MAX (255).
  std::string name = base.substr(0, 200) + ".tmp." + std::to_string(::getpid());
  if (attempt == 0) return name;  // the common case; taken only by a leftover or a plant
  thread_local std::mt19937_64 rng{std::random_device{}()};
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, ".%016llx", static_cast<unsigned long long>(rng()));
  return name + suffix;
}

// Creates a fresh temporary in `dir` (never following or reusing anything there).
int create_temporary(int dir, const std::string& path, const std::function<std::string(int)>& candidate,
                     std::string& name) {
  for (int attempt = 0; attempt < kMaxTempAttempts; ++attempt) {
    name = candidate(attempt);
    for (;;) {
      const int fd = ::openat(dir, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
      if (fd >= 0) return fd;
      if (errno != EINTR) break;
    }
    if (errno != EEXIST && errno != ELOOP) throw_output_error(path, errno);
  }
  throw IoError("cannot write '" + path + "': no free temporary name after " + std::to_string(kMaxTempAttempts) +
                " attempts");
}

bool write_all(int fd, const std::vector<unsigned char>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}
}  // namespace

namespace {
// Opens `path` for reading and refuses anything but a regular file no larger than
// `max_bytes`; returns the descriptor and its size.
int open_regular(const std::string& path, std::size_t max_bytes, std::size_t& size) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below anyway.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (fd.get() < 0) throw UserError("", "cannot read '" + path + "': " + std::strerror(errno), "bad_input");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0)
    throw UserError("", "cannot read '" + path + "': " + std::strerror(errno), "bad_input");
  if (!S_ISREG(st.st_mode))
    throw UserError("", "cannot read '" + path + "': it is " + file_type(st.st_mode) + ", not a regular file",
                    "bad_input");
  size = static_cast<std::size_t>(st.st_size);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw UserError("", too_large("'" + path + "' (" + mib(size) + ")", max_bytes), "bad_input");
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  return fd.release();
}
}  // namespace

std::string read_input(const std::string& path, std::size_t max_bytes) {
  if (path == "-") return read_limited(STDIN_FILENO, "stdin", max_bytes, 0);
  std::size_t size = 0;
  Fd fd(open_regular(path, max_bytes, size));
  return read_limited(fd.get(), "'" + path + "'", max_bytes, size);
}

void for_each_line(const std::string& path, std::size_t max_line_bytes,
                   const std::function<void(std::size_t number, const std::string* text)>& line) {
  std::size_t size = 0;
  Fd fd(open_regular(path, std::numeric_limits<std::size_t>::max(), size));
  std::string current;
  bool too_long = false;
  std::size_t number = 1;
  auto emit = [&] {
    line(number++, too_long ? nullptr : &current);
    current.clear();
    too_long = false;
  };
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw UserError("", "cannot read '" + path + "': " + std::strerror(errno), "bad_input");
    if (n == 0) break;
    for (const char* p = chunk; p < chunk + n;) {
      const char* end = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(chunk + n - p)));
      const char* stop = end ? end : chunk + n;
      const std::size_t len = static_cast<std::size_t>(stop - p);
      if (!too_long && current.size() + len > max_line_bytes) {
        too_long = true;
        current = std::string();  // give the memory back
      }
      if (!too_long) current.append(p, len);
      if (!end) break;
      emit();
      p = end + 1;
    }
  }
  if (!current.empty() || too_long) emit();
}

void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::string base = std::filesystem::path(path).filename().string();
  write_file_atomic(path, bytes, [&base](int attempt) { return default_candidate(base, attempt); });
}

void write_file_atomic(const std::string& path, const std::vector<unsigned char>& bytes,
                       const std::function<std::string(int attempt)>& candidate) {
  const std::filesystem::path p(path);
  const std::string base = p.filename().string();
  if (base.empty() || base == "." || base == "..")
    throw UserError("", "cannot write '" + path + "': not a file name", "bad_output");
  const std::string dir_name = p.parent_path().empty() ? "." : p.parent_path().string();
  Fd dir(::open(dir_name.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) throw_output_error(path, errno);
  struct stat st {};
  if (::fstatat(dir.get(), base.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISREG(st.st_mode) &&
      !S_ISLNK(st.st_mode))
    throw UserError("", "cannot write '" + path + "': it is " + file_type(st.st_mode) + ", not a regular file",
                    "bad_output");

  std::string tmp;
  Fd file(create_temporary(dir.get(), path, candidate, tmp));
  auto fail = [&](int err) {
    file.reset();
    ::unlinkat(dir.get(), tmp.c_str(), 0);
    throw_output_error(path, err);
  };
  if (!write_all(file.get(), bytes)) fail(errno);
  if (::fsync(file.get()) != 0) fail(errno);
  if (::close(file.release()) != 0) fail(errno);
  if (::renameat(dir.get(), tmp.c_str(), dir.get(), base.c_str()) != 0) fail(errno);
  // Make the rename durable; a file system that cannot sync directories says EINVAL.
  if (::fsync(dir.get()) != 0 && errno != EINVAL && errno != EROFS) throw_output_error(path, errno);
}

void write_stdout(const std::vector<unsigned char>& bytes) {
  std::fflush(stdout);  // anything buffered goes first, never into the middle of the image
  if (!write_all(STDOUT_FILENO, bytes)) throw IoError(std::string("cannot write to stdout: ") + std::strerror(errno));
}

}  // namespace tpps::cli
