#include "ge/core/content_cache.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "ge/core/error.h"
#include "temp_files.h"

namespace ge {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

constexpr std::uint64_t kKey = 0x00c0ffee12345678;

std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

// A toy format for the parse tests: the text must end with the word "end".
std::string ParseEnded(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.size() < 3 || text.compare(text.size() - 3, 3, "end") != 0) {
    throw InputError(path + ": truncated");
  }
  return text;
}

TEST(ContentCacheTest, NamesEntriesByTheKeyInTheirFolder) {
  const testing::TempDir dir;
  const ContentCache maps(dir.Path("root"), {"maps", "", ".bt"});
  EXPECT_EQ(maps.PathOf(kKey), dir.Path("root/maps/00c0ffee12345678.bt"));
  const ContentCache hulls(dir.Path("root"), {"", "decomposition-", ".bin"});
  EXPECT_EQ(hulls.PathOf(0xab), dir.Path("root/decomposition-00000000000000ab.bin"));
  EXPECT_FALSE(fs::exists(dir.Path("root")));  // nothing is made before a write
}

TEST(ContentCacheTest, HitAfterWrite) {
  const testing::TempDir dir;
  const ContentCache cache(dir.Path("cache"), {"nested/kind", "k-", ".bin"});
  EXPECT_EQ(cache.Read(kKey), std::nullopt);
  const std::string bytes("binary\0payload", 14);
  cache.Write(kKey, bytes);
  EXPECT_EQ(cache.Read(kKey), bytes);
  EXPECT_EQ(cache.Read(kKey + 1), std::nullopt);
  // Only the entry is left, no temporaries.
  EXPECT_EQ(FilesIn(dir.Path("cache/nested/kind")),
            std::vector<std::string>{"k-00c0ffee12345678.bin"});
}

TEST(ContentCacheTest, FileEntriesAreParsedAndWrittenByPath) {
  const testing::TempDir dir;
  const ContentCache cache(dir.Path("cache"), {"", "", ".txt"});
  std::string written_at;
  cache.WriteFile(kKey, [&](const std::string& path) {
    written_at = path;
    std::ofstream(path) << "a whole entry, end";
  });
  EXPECT_EQ(fs::path(written_at).parent_path(), fs::path(dir.Path("cache")));
  EXPECT_NE(written_at, cache.PathOf(kKey));  // a temporary, renamed afterwards
  std::string parsed;
  EXPECT_TRUE(cache.ReadFile(kKey, [&](const std::string& path) { parsed = ParseEnded(path); }));
  EXPECT_EQ(parsed, "a whole entry, end");
  bool called = false;
  EXPECT_FALSE(cache.ReadFile(kKey + 1, [&](const std::string&) { called = true; }));
  EXPECT_FALSE(called);  // a missing entry is not handed to the parser
}

TEST(ContentCacheTest, CorruptOrTruncatedEntryIsAMissAndIsRewritten) {
  const testing::TempDir dir;
  const ContentCache cache(dir.Path("cache"), {"", "", ".txt"});
  const auto parse = [](const std::string& path) { ParseEnded(path); };
  for (const std::string& damaged : {std::string("a whole en"), std::string()}) {
    dir.Write("cache/00c0ffee12345678.txt", damaged);
    EXPECT_FALSE(cache.ReadFile(kKey, parse));
    cache.Write(kKey, "a whole entry, end");
    EXPECT_TRUE(cache.ReadFile(kKey, parse));
    EXPECT_EQ(cache.Read(kKey), "a whole entry, end");
  }
}

TEST(ContentCacheTest, WriterErrorsLeaveNoTemporary) {
  const testing::TempDir dir;
  const ContentCache cache(dir.Path("cache"), {"", "", ".txt"});
  EXPECT_THAT(
      [&] {
        cache.WriteFile(kKey, [](const std::string& path) {
          std::ofstream(path) << "half";
          throw InputError(path + ": cannot write the map");
        });
      },
      ThrowsMessage<InputError>(HasSubstr(": cannot write the map")));
  EXPECT_TRUE(FilesIn(dir.Path("cache")).empty());
}

TEST(ContentCacheTest, ConcurrentWritersLeaveOneWholeEntry) {
  const testing::TempDir dir;
  const ContentCache cache(dir.Path("cache"), {"", "", ".bin"});
  const std::string a(1 << 20, 'a'), b(1 << 20, 'b');
  // Another process and two threads of this one write the same key while a third reads it.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    for (int i = 0; i < 20; ++i) cache.Write(kKey, b);
    _exit(0);
  }
  bool torn = false;
  std::thread reader([&] {
    for (int i = 0; i < 200; ++i) {
      const std::optional<std::string> seen = cache.Read(kKey);
      if (seen && *seen != a && *seen != b) torn = true;
    }
  });
  std::vector<std::thread> writers;
  for (const std::string* bytes : {&a, &b}) {
    writers.emplace_back([&, bytes] {
      for (int i = 0; i < 20; ++i) cache.Write(kKey, *bytes);
    });
  }
  for (std::thread& t : writers) t.join();
  reader.join();
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_FALSE(torn);
  const std::optional<std::string> last = cache.Read(kKey);
  ASSERT_TRUE(last.has_value());
  EXPECT_TRUE(*last == a || *last == b);
  EXPECT_EQ(FilesIn(dir.Path("cache")), std::vector<std::string>{"00c0ffee12345678.bin"});
}

TEST(ContentCacheTest, FolderThatCannotBeCreatedThrowsWithItsPath) {
  const testing::TempDir dir;
  const std::string blocker = dir.Write("file", "not a folder");
  const ContentCache in_root(blocker, {"", "", ".bin"});
  EXPECT_EQ(in_root.Read(kKey), std::nullopt);  // reading never fails
  EXPECT_THAT(
      [&] { in_root.Write(kKey, "x"); },
      ThrowsMessage<InputError>(HasSubstr("cache_dir (" + blocker + ") could not be created")));
  const ContentCache below(blocker, {"maps", "", ".bt"});
  EXPECT_THAT([&] { below.Write(kKey, "x"); },
              ThrowsMessage<InputError>(
                  HasSubstr("cache_dir (" + blocker + "/maps) could not be created")));
}

TEST(ContentCacheTest, EmptyRootDisablesTheCache) {
  const ContentCache cache("", {"maps", "", ".bt"});
  EXPECT_FALSE(cache.enabled());
  EXPECT_EQ(cache.PathOf(kKey), "");
  cache.Write(kKey, "x");
  EXPECT_EQ(cache.Read(kKey), std::nullopt);
  EXPECT_FALSE(cache.ReadFile(kKey, [](const std::string&) {}));
}

/// Sets an environment variable for one scope (nullptr unsets it), restoring it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    if (value == nullptr) {
      unsetenv(name);
    } else {
      setenv(name, value, 1);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_{false};
  std::string old_;
};

TEST(DefaultCacheDirTest, FollowsTheEnvironmentInOrder) {
  ScopedEnv ge("GE_CACHE_DIR", "/somewhere/ge");
  ScopedEnv xdg("XDG_CACHE_HOME", "/xdg");
  ScopedEnv home("HOME", "/home/user");
  EXPECT_EQ(DefaultCacheDir(), "/somewhere/ge");
  {
    ScopedEnv empty_ge("GE_CACHE_DIR", "");  // set but empty counts as unset
    EXPECT_EQ(DefaultCacheDir(), "/xdg/gripper-eval");
  }
  ScopedEnv no_ge("GE_CACHE_DIR", nullptr);
  EXPECT_EQ(DefaultCacheDir(), "/xdg/gripper-eval");
  {
    ScopedEnv relative_xdg("XDG_CACHE_HOME", "relative");  // the XDG spec ignores these
    EXPECT_EQ(DefaultCacheDir(), "/home/user/.cache/gripper-eval");
  }
  ScopedEnv no_xdg("XDG_CACHE_HOME", nullptr);
  EXPECT_EQ(DefaultCacheDir(), "/home/user/.cache/gripper-eval");
  ScopedEnv no_home("HOME", nullptr);
  EXPECT_EQ(DefaultCacheDir(), (fs::temp_directory_path() / "gripper-eval-cache").string());
}

}  // namespace
}  // namespace ge
