// Unit tests of cli/file_io: capped regular-file inputs, atomic outputs that never follow a
// planted symlink, I/O errors told apart from bad paths.
#include <csignal>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/file_io.h"
#include "renderer/core/error.h"

using namespace tpps::cli;
namespace fs = std::filesystem;

namespace {
// A fresh directory per test, removed afterwards.
class FileIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tpps-file-io-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static void put(const std::string& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }
  static std::string get(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path dir_;
};

const std::vector<unsigned char> kBytes = {'n', 'e', 'w'};

std::string kind_of_user_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const tpps::UserError& e) {
    return e.kind() + ": " + e.message();
  }
  return "no error";
}
}  // namespace

TEST_F(FileIo, PlantedSymlinksAtTemporaryNamesAreNeverFollowed) {
  put(path("victim"), "precious");
  fs::create_symlink(path("victim"), path("a"));
  fs::create_symlink(path("created-by-following"), path("b"));  // dangling: O_CREAT would create its target
  const char* names[] = {"a", "b", "c"};
  write_file_atomic(path("out.png"), kBytes, [&](int attempt) { return std::string(names[attempt]); });
  EXPECT_EQ(get(path("victim")), "precious");
  EXPECT_FALSE(fs::exists(path("created-by-following")));
  EXPECT_TRUE(fs::is_symlink(path("a")) && fs::is_symlink(path("b")));  // left as they were
  EXPECT_FALSE(fs::is_symlink(path("out.png")));
  EXPECT_EQ(get(path("out.png")), "new");
  EXPECT_FALSE(fs::exists(path("c")));  // renamed
}

TEST_F(FileIo, NoFreeTemporaryNameLeavesTheOutputUntouched) {
  put(path("out.png"), "old");
  fs::create_symlink(path("victim"), path("taken"));
  EXPECT_THROW(write_file_atomic(path("out.png"), kBytes, [](int) { return std::string("taken"); }), IoError);
  EXPECT_EQ(get(path("out.png")), "old");
  EXPECT_FALSE(fs::exists(path("victim")));
}

TEST_F(FileIo, DefaultTemporaryNameTakenFallsBackToAnother) {
  put(path("victim"), "precious");
  fs::create_symlink(path("victim"), path("out.png.tmp." + std::to_string(::getpid())));
  write_file_atomic(path("out.png"), kBytes);
  EXPECT_EQ(get(path("victim")), "precious");
  EXPECT_EQ(get(path("out.png")), "new");
  std::size_t leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir_)) leftovers += e.path().filename().string().find(".tmp.") != std::string::npos;
  EXPECT_EQ(leftovers, 1u);  // only the planted link
}

TEST_F(FileIo, AnOutputSymlinkIsReplacedNotFollowed) {
  put(path("target"), "precious");
  fs::create_symlink(path("target"), path("out.png"));
  write_file_atomic(path("out.png"), kBytes);
  EXPECT_EQ(get(path("target")), "precious");
  EXPECT_FALSE(fs::is_symlink(path("out.png")));
  EXPECT_EQ(get(path("out.png")), "new");
}

TEST_F(FileIo, BadOutputPathsAreUserErrors) {
  ASSERT_EQ(::mkfifo(path("fifo.png").c_str(), 0644), 0);
  EXPECT_EQ(kind_of_user_error([&] { write_file_atomic(path("fifo.png"), kBytes); }),
            "bad_output: cannot write '" + path("fifo.png") + "': it is a FIFO, not a regular file");
  EXPECT_TRUE(fs::is_fifo(path("fifo.png")));
  put(path("file"), "x");
  EXPECT_EQ(kind_of_user_error([&] { write_file_atomic(path("file/out.png"), kBytes); }),
            "bad_output: cannot write '" + path("file/out.png") + "': Not a directory");
  EXPECT_EQ(kind_of_user_error([&] { write_file_atomic(path("missing/out.png"), kBytes); }),
            "bad_output: cannot write '" + path("missing/out.png") + "': No such file or directory");
}

TEST_F(FileIo, AFailingWriteIsAnIoErrorAndLeavesNothing) {
  put(path("out.png"), "old");
  // RLIMIT_FSIZE fails the write with EFBIG even for root (SIGXFSZ ignored, as a shell's
  // `ulimit -f` with a trap would).
  struct rlimit saved {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 2;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    write_file_atomic(path("out.png"), kBytes);
  } catch (const IoError& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(message, "cannot write '" + path("out.png") + "': File too large");
  EXPECT_EQ(get(path("out.png")), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(FileIo, InputsMustBeRegularFilesWithinTheLimit) {
  put(path("ten"), "0123456789");
  EXPECT_EQ(read_input(path("ten"), 10), "0123456789");
  EXPECT_EQ(kind_of_user_error([&] { read_input(path("ten"), 9); }),
            "bad_input: cannot read '" + path("ten") + "' (0.0 MiB): larger than the limit of 0.0 MiB (9 bytes)");
  EXPECT_EQ(kind_of_user_error([&] { read_input(dir_.string()); }),
            "bad_input: cannot read '" + dir_.string() + "': it is a directory, not a regular file");
  EXPECT_EQ(kind_of_user_error([] { read_input("/dev/zero"); }),
            "bad_input: cannot read '/dev/zero': it is a character device, not a regular file");
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);  // no writer: must not block
  EXPECT_EQ(kind_of_user_error([&] { read_input(path("fifo")); }),
            "bad_input: cannot read '" + path("fifo") + "': it is a FIFO, not a regular file");
  fs::create_symlink(path("ten"), path("link"));  // reading through a symlink is fine
  EXPECT_EQ(read_input(path("link")), "0123456789");
  fs::resize_file(path("ten"), kMaxInputBytes + 1);  // sparse: refused by its size, unread
  EXPECT_NE(kind_of_user_error([&] { read_input(path("ten")); }).find("larger than the limit of 64.0 MiB"),
            std::string::npos);
}

TEST_F(FileIo, LinesOverTheLimitAreSkippedOneByOne) {
  put(path("jobs"), "one\n" + std::string(100, 'x') + "\nthree\n\nlast");
  std::vector<std::string> seen;
  for_each_line(path("jobs"), 10, [&](std::size_t n, const std::string* text) {
    seen.push_back(std::to_string(n) + ":" + (text ? *text : "<too long>"));
  });
  EXPECT_EQ(seen, (std::vector<std::string>{"1:one", "2:<too long>", "3:three", "4:", "5:last"}));
}
