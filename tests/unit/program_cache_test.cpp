// The persistent program cache: the file format's checks (truncated, flipped, foreign, wrong
// key), concurrent writers, eviction, where it lives; then through the GL driver: a second
// device loads the program from disk and draws the same bytes, a bad entry is compiled
// again and rewritten, a binary the driver refuses is compiled again, no cache works.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "renderer/gl/program_cache.h"
#include "renderer/gl/render_device.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

namespace fs = std::filesystem;
using gl::DiskProgramCache;
using gl::ProgramEntry;
using gl::ProgramKey;
using Status = DiskProgramCache::Status;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("tpps-program-cache-" + std::to_string(::getpid()) + "-" +
                                         info->test_suite_name() + "-" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<unsigned char> bytes_of(std::size_t n, unsigned char seed) {
  std::vector<unsigned char> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<unsigned char>(seed + i * 7);
  return v;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_file(const fs::path& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

// Sets a file's modification (= last use) time `seconds` into the past.
void age(const fs::path& p, int seconds) {
  const timespec times[2] = {{::time(nullptr) - seconds, 0}, {::time(nullptr) - seconds, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, p.c_str(), times, 0), 0);
}

const ProgramKey kKeyA = gl::program_key({"vertex A", "fragment A"});
const ProgramKey kKeyB = gl::program_key({"vertex B", "fragment B"});

TEST(ProgramCacheFile, StoresAndLoadsEntries) {
  TempDir dir;
  DiskProgramCache cache(dir.str());
  EXPECT_EQ(cache.load(kKeyA).status, Status::Miss);
  ASSERT_TRUE(cache.store(kKeyA, {0x875f, bytes_of(5000, 1)}));
  DiskProgramCache::Lookup hit = cache.load(kKeyA);
  ASSERT_EQ(hit.status, Status::Hit) << hit.problem;
  EXPECT_EQ(hit.entry.binary_format, 0x875fu);
  EXPECT_EQ(hit.entry.binary, bytes_of(5000, 1));
  // Validated only: no binary format, no bytes.
  ASSERT_TRUE(cache.store(kKeyB, {}));
  hit = cache.load(kKeyB);
  ASSERT_EQ(hit.status, Status::Hit) << hit.problem;
  EXPECT_EQ(hit.entry.binary_format, 0u);
  EXPECT_TRUE(hit.entry.binary.empty());
  EXPECT_EQ(fs::path(cache.path_of(kKeyA)).parent_path(), dir.path());
}

TEST(ProgramCacheFile, KeysSeparateParts) {
  EXPECT_FALSE(gl::program_key({"ab", "c"}) == gl::program_key({"a", "bc"}));
  EXPECT_FALSE(gl::program_key({"a"}) == gl::program_key({"a", ""}));
  EXPECT_TRUE(gl::program_key({"x", "y"}) == gl::program_key({"x", "y"}));
  EXPECT_EQ(kKeyA.hex().size(), 32u);
}

// Each way an entry can be damaged is reported as Bad (never a Hit, never a crash) and the
// next store replaces it.
struct Damage {
  const char* name;
  void (*apply)(const fs::path& entry, const fs::path& other_entry);
  bool needs_payload = false;  // damages the binary (an entry without one cannot have it)
  bool makes_directory = false;
};

const Damage kDamages[] = {
    {"empty", [](const fs::path& p, const fs::path&) { write_file(p, ""); }},
    {"truncated header", [](const fs::path& p, const fs::path&) { fs::resize_file(p, 40); }},
    {"truncated payload", [](const fs::path& p, const fs::path&) { fs::resize_file(p, fs::file_size(p) - 1); }},
    {"one byte longer", [](const fs::path& p, const fs::path&) { write_file(p, read_file(p) + "x"); }},
    {"flipped payload byte",
     [](const fs::path& p, const fs::path&) {
       std::string d = read_file(p);
       d[64 + d.size() / 3] ^= 0x10;
       write_file(p, d);
     },
     true},
    {"flipped last payload byte",
     [](const fs::path& p, const fs::path&) {
       std::string d = read_file(p);
       d.back() ^= 0x01;
       write_file(p, d);
     },
     true},
    {"flipped binary format",
     [](const fs::path& p, const fs::path&) {
       std::string d = read_file(p);
       d[32] ^= 0x01;
       write_file(p, d);
     }},
    {"wrong key", [](const fs::path& p, const fs::path& other) { fs::copy_file(other, p, fs::copy_options::overwrite_existing); }},
    {"foreign file", [](const fs::path& p, const fs::path&) { write_file(p, std::string(9000, 'z')); }},
    {"a directory",
     [](const fs::path& p, const fs::path&) {
       fs::remove(p);
       fs::create_directory(p);
     },
     false, true},
};

TEST(ProgramCacheFile, DamagedEntriesAreBadAndReplaced) {
  for (const Damage& damage : kDamages) {
    SCOPED_TRACE(damage.name);
    TempDir dir;
    DiskProgramCache cache(dir.str());
    ASSERT_TRUE(cache.store(kKeyA, {0x875f, bytes_of(5000, 3)}));
    ASSERT_TRUE(cache.store(kKeyB, {0x875f, bytes_of(5000, 3)}));
    damage.apply(cache.path_of(kKeyA), cache.path_of(kKeyB));
    const DiskProgramCache::Lookup bad = cache.load(kKeyA);
    EXPECT_EQ(bad.status, Status::Bad);
    EXPECT_FALSE(bad.problem.empty());
    if (fs::is_directory(cache.path_of(kKeyA))) fs::remove(cache.path_of(kKeyA));  // rename cannot replace it
    ASSERT_TRUE(cache.store(kKeyA, {0x875f, bytes_of(6000, 4)}));
    const DiskProgramCache::Lookup again = cache.load(kKeyA);
    ASSERT_EQ(again.status, Status::Hit) << again.problem;
    EXPECT_EQ(again.entry.binary, bytes_of(6000, 4));
  }
}

TEST(ProgramCacheFile, ConcurrentWritersLeaveAValidEntry) {
  // Two writers replace one entry with different contents while a reader reads it: every
  // read is a whole entry (one of the two), never a torn or truncated one.
  TempDir dir;
  const ProgramEntry first{0x875f, bytes_of(200000, 1)}, second{0x875f, bytes_of(150000, 2)};
  std::atomic<bool> done{false};
  std::atomic<int> bad{0}, hits{0};
  std::thread reader([&] {
    DiskProgramCache cache(dir.str());
    while (!done) {
      const DiskProgramCache::Lookup l = cache.load(kKeyA);
      if (l.status == Status::Bad || (l.status == Status::Hit && l.entry.binary != first.binary &&
                                      l.entry.binary != second.binary))
        ++bad;
      if (l.status == Status::Hit) ++hits;
    }
  });
  auto writer = [&](const ProgramEntry& entry) {
    DiskProgramCache cache(dir.str());
    for (int i = 0; i < 150; ++i) EXPECT_TRUE(cache.store(kKeyA, entry));
  };
  std::thread a(writer, first), b(writer, second);
  a.join();
  b.join();
  done = true;
  reader.join();
  EXPECT_EQ(bad, 0);
  EXPECT_GT(hits, 0);
  const DiskProgramCache::Lookup last = DiskProgramCache(dir.str()).load(kKeyA);
  ASSERT_EQ(last.status, Status::Hit) << last.problem;
  EXPECT_TRUE(last.entry.binary == first.binary || last.entry.binary == second.binary);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().filename().string().rfind(".tmp-", 0), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 1);
}

TEST(ProgramCacheFile, EvictsLeastRecentlyUsedBeyondTheLimits) {
  TempDir dir;
  DiskProgramCache cache(dir.str(), {/*max_bytes=*/1 << 20, /*max_entries=*/3});
  std::vector<ProgramKey> keys;
  for (int i = 0; i < 3; ++i) {
    keys.push_back(gl::program_key({"program", std::to_string(i)}));
    ASSERT_TRUE(cache.store(keys[i], {0x875f, bytes_of(1000, i)}));
    age(cache.path_of(keys[i]), 300 - 10 * i);  // 0 oldest
  }
  ASSERT_EQ(cache.load(keys[0]).status, Status::Hit);  // used now: 1 is the oldest
  keys.push_back(gl::program_key({"program", "3"}));
  ASSERT_TRUE(cache.store(keys[3], {0x875f, bytes_of(1000, 3)}));
  EXPECT_EQ(cache.load(keys[0]).status, Status::Hit);
  EXPECT_EQ(cache.load(keys[1]).status, Status::Miss);
  EXPECT_EQ(cache.load(keys[2]).status, Status::Hit);
  EXPECT_EQ(cache.load(keys[3]).status, Status::Hit);

  // The byte bound: two 600 KiB entries do not fit in 1 MiB; the older goes.
  age(cache.path_of(keys[3]), 100);
  const ProgramKey big = gl::program_key({"big"});
  ASSERT_TRUE(cache.store(big, {0x875f, bytes_of(600 << 10, 9)}));
  const ProgramKey big2 = gl::program_key({"big2"});
  ASSERT_TRUE(cache.store(big2, {0x875f, bytes_of(600 << 10, 8)}));
  EXPECT_EQ(cache.load(big2).status, Status::Hit);
  EXPECT_EQ(cache.load(big).status, Status::Miss);
  std::uint64_t total = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) total += fs::file_size(e.path());
  EXPECT_LE(total, 1u << 20);
}

TEST(ProgramCacheFile, RemovesTemporariesOfKilledWritersOnly) {
  TempDir dir;
  DiskProgramCache cache(dir.str());
  const fs::path stale = dir.path() / ".tmp-dead-writer", fresh = dir.path() / ".tmp-live-writer",
                 foreign = dir.path() / "notes.txt";
  for (const fs::path& p : {stale, fresh, foreign}) write_file(p, "partial");
  age(stale, 7200);
  age(foreign, 7200);
  cache.evict();
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(fresh));
  EXPECT_TRUE(fs::exists(foreign));
}

TEST(ProgramCacheFile, UnusableDirectoryIsAMissNotAnError) {
  TempDir dir;
  write_file(dir.path() / "file", "x");
  DiskProgramCache cache((dir.path() / "file" / "cache").string());
  EXPECT_FALSE(cache.store(kKeyA, {0x875f, bytes_of(10, 1)}));
  EXPECT_EQ(cache.load(kKeyA).status, Status::Miss);
}

TEST(ProgramCacheFile, DirectoryFromTheEnvironment) {
  auto dir_with = [](std::map<std::string, std::string> env) {
    return gl::program_cache_dir_from_env([&env](const char* name) -> const char* {
      auto it = env.find(name);
      return it == env.end() ? nullptr : it->second.c_str();
    });
  };
  EXPECT_EQ(dir_with({{"HOME", "/home/u"}}), "/home/u/.cache/tpps");
  EXPECT_EQ(dir_with({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "/xdg"}}), "/xdg/tpps");
  EXPECT_EQ(dir_with({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "relative"}}), "/home/u/.cache/tpps");
  EXPECT_EQ(dir_with({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "/xdg"}, {"TPPS_CACHE_DIR", "/c"}}), "/c");
  EXPECT_EQ(dir_with({{"TPPS_CACHE_DIR", "/c"}, {"TPPS_NO_DISK_CACHE", "1"}}), "");
  EXPECT_EQ(dir_with({{"TPPS_CACHE_DIR", "/c"}, {"TPPS_NO_DISK_CACHE", "0"}}), "/c");
  EXPECT_EQ(dir_with({{"TPPS_CACHE_DIR", ""}, {"HOME", "/h"}}), "/h/.cache/tpps");
  EXPECT_EQ(dir_with({}), "");
}

// --- Through the driver ----------------------------------------------------------------

using nlohmann::json;

// A curved solid through newton at 48x40, colour and depth read back.
RenderPlan test_plan() {
  const json scene = {{"solids", {{{"points", {{"O", {0, 0, 0}}, {"X", {1, 0, 0}}, {"Y", {0, 1, 0}}, {"Z", {0, 0, 1}}}},
                                    {"weights", {{"X", "u*(1+v*w/3)"}, {"Y", "v"}, {"Z", "w"}}}}}},
                      {"image", {{"width", 48}, {"height", 40}}},
                      {"method", "newton"}};
  return plan_render(resolve_scene(parse_scene(scene)), kOutColor | kOutDepth);
}

gl::PlatformOptions with_cache(const std::string& dir) {
  gl::PlatformOptions options;
  options.program_cache_dir = dir;
  return options;
}

DrawResult draw_on_new_device(const gl::PlatformOptions& options) {
  RenderDevice device(options);
  return device.draw(test_plan());
}

// The single entry in `dir` (the test plan's program).
fs::path only_entry(const TempDir& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.path().extension() == ".tpps-program") found.push_back(e.path());
  EXPECT_EQ(found.size(), 1u);
  return found.empty() ? fs::path() : found[0];
}

ProgramKey key_of(const fs::path& entry) {
  ProgramKey key;
  const std::string hex = entry.stem().string();
  for (std::size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<std::uint8_t>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
  return key;
}

void expect_same_image(const DrawResult& a, const DrawResult& b) {
  ASSERT_EQ(a.frame.color.size(), b.frame.color.size());
  ASSERT_EQ(a.frame.depth.size(), b.frame.depth.size());
  EXPECT_EQ(std::memcmp(a.frame.color.data(), b.frame.color.data(), a.frame.color.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.frame.depth.data(), b.frame.depth.data(), a.frame.depth.size() * sizeof(float)), 0);
}

// What a second device reports when the entry is good: "disk" where the driver gives
// program binaries (llvmpipe with Mesa's disk cache on), else a compile that skipped glslang.
void expect_from_cache(const DrawResult& r, const fs::path& entry, const std::string& dir) {
  const DiskProgramCache::Lookup l = DiskProgramCache(dir).load(key_of(entry));
  ASSERT_EQ(l.status, Status::Hit) << l.problem;
  EXPECT_EQ(r.stats.program_source, l.entry.binary_format ? "disk" : "compiled");
  EXPECT_EQ(r.stats.validate_ms, 0.0);
}

TEST(ProgramCacheDriver, SecondDeviceLoadsFromDiskAndDrawsTheSameBytes) {
  TempDir dir;
  const DrawResult first = draw_on_new_device(with_cache(dir.str()));
  EXPECT_EQ(first.stats.program_source, "compiled");
  EXPECT_GT(first.stats.validate_ms, 0.0);
  const fs::path entry = only_entry(dir);
  ASSERT_FALSE(entry.empty());
  {
    RenderDevice second(with_cache(dir.str()));
    const DrawResult again = second.draw(test_plan());
    expect_from_cache(again, entry, dir.str());
    expect_same_image(first, again);
    const DrawResult memory = second.draw(test_plan());
    EXPECT_EQ(memory.stats.program_source, "memory");
    EXPECT_TRUE(memory.stats.cache_hit);
    expect_same_image(first, memory);
  }
  EXPECT_GT(first.stats.context.total_ms, 0.0);
}

TEST(ProgramCacheDriver, DamagedEntryIsCompiledAgainAndRewritten) {
  for (const Damage& damage : kDamages) {
    SCOPED_TRACE(damage.name);
    TempDir dir;
    const DrawResult first = draw_on_new_device(with_cache(dir.str()));
    const fs::path entry = only_entry(dir);
    ASSERT_FALSE(entry.empty());
    const std::string good = read_file(entry);
    if (damage.makes_directory || (damage.needs_payload && good.size() <= 64)) continue;
    const ProgramKey other = gl::program_key({"another program"});
    DiskProgramCache(dir.str()).store(other, {0x875f, bytes_of(good.size() - 64, 5)});
    damage.apply(entry, DiskProgramCache(dir.str()).path_of(other));
    ASSERT_EQ(DiskProgramCache(dir.str()).load(key_of(entry)).status, Status::Bad);

    const DrawResult r = draw_on_new_device(with_cache(dir.str()));
    EXPECT_EQ(r.stats.program_source, "compiled");
    EXPECT_GT(r.stats.validate_ms, 0.0) << "a bad entry vouches for nothing";
    expect_same_image(first, r);
    const DiskProgramCache::Lookup l = DiskProgramCache(dir.str()).load(key_of(entry));
    EXPECT_EQ(l.status, Status::Hit) << "rewritten: " << l.problem;
  }
}

TEST(ProgramCacheDriver, BinaryTheDriverRefusesIsCompiledAgain) {
  // Checksums right, contents wrong (another driver build): glProgramBinary fails, the
  // program is compiled from source and the entry replaced; the device stays healthy.
  for (std::uint32_t format : {0x875fu, 0x1234u}) {
    SCOPED_TRACE(format);
    TempDir dir;
    const DrawResult first = draw_on_new_device(with_cache(dir.str()));
    const fs::path entry = only_entry(dir);
    ASSERT_FALSE(entry.empty());
    const std::vector<unsigned char> garbage = bytes_of(30000, 11);
    ASSERT_TRUE(DiskProgramCache(dir.str()).store(key_of(entry), {format, garbage}));

    RenderDevice device(with_cache(dir.str()));
    const DrawResult r = device.draw(test_plan());
    EXPECT_EQ(r.stats.program_source, "compiled");
    EXPECT_TRUE(device.healthy());
    expect_same_image(first, r);
    const DiskProgramCache::Lookup l = DiskProgramCache(dir.str()).load(key_of(entry));
    ASSERT_EQ(l.status, Status::Hit) << l.problem;
    EXPECT_NE(l.entry.binary, garbage);
  }
}

TEST(ProgramCacheDriver, WithoutADirectoryEveryDeviceCompiles) {
  TempDir dir;
  const DrawResult first = draw_on_new_device(gl::PlatformOptions{});
  const DrawResult second = draw_on_new_device(gl::PlatformOptions{});
  EXPECT_EQ(first.stats.program_source, "compiled");
  EXPECT_EQ(second.stats.program_source, "compiled");
  EXPECT_GT(second.stats.validate_ms, 0.0);
  expect_same_image(first, second);
}

}  // namespace
}  // namespace tpps
