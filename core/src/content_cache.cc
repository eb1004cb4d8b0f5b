#include "ge/core/content_cache.h"

#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>
#include <utility>

#include "ge/core/error.h"

namespace ge {
namespace {

namespace fs = std::filesystem;

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

// A name no other process, thread or call uses at the same time.
fs::path TemporaryBeside(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << file.filename().string() << ".tmp." << ::getpid() << "."
       << std::hash<std::thread::id>{}(std::this_thread::get_id()) << "." << counter++;
  return file.parent_path() / name.str();
}

}  // namespace

std::string DefaultCacheDir() {
  if (std::string dir = Env("GE_CACHE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = Env("XDG_CACHE_HOME"); !xdg.empty() && fs::path(xdg).is_absolute()) {
    return (fs::path(xdg) / "gripper-eval").string();
  }
  if (std::string home = Env("HOME"); !home.empty()) {
    return (fs::path(home) / ".cache" / "gripper-eval").string();
  }
  std::error_code ec;
  fs::path temp = fs::temp_directory_path(ec);
  if (ec || temp.empty()) temp = "/tmp";
  return (temp / "gripper-eval-cache").string();
}

ContentCache::ContentCache(const std::string& root, CacheEntryName name)
    : folder_(root.empty() || name.folder.empty() ? root : (fs::path(root) / name.folder).string()),
      name_(std::move(name)) {}

std::string ContentCache::PathOf(std::uint64_t key) const {
  if (!enabled()) return "";
  char digits[17];
  std::snprintf(digits, sizeof(digits), "%016" PRIx64, key);
  return (fs::path(folder_) / (name_.prefix + digits + name_.extension)).string();
}

std::optional<std::string> ContentCache::Read(std::uint64_t key) const {
  if (!enabled()) return std::nullopt;
  std::ifstream in(PathOf(key), std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  return bytes;
}

bool ContentCache::ReadFile(std::uint64_t key,
                            const std::function<void(const std::string& path)>& parse) const {
  if (!enabled()) return false;
  const std::string path = PathOf(key);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  try {
    parse(path);
  } catch (const InputError&) {
    return false;
  }
  return true;
}

void ContentCache::Write(std::uint64_t key, std::string_view bytes) const {
  WriteFile(key, [&bytes](const std::string& path) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw InputError("cache file (" + path + ") could not be written");
  });
}

void ContentCache::WriteFile(std::uint64_t key,
                             const std::function<void(const std::string& path)>& write) const {
  if (!enabled()) return;
  std::error_code ec;
  fs::create_directories(folder_, ec);
  if (ec || !fs::is_directory(folder_, ec)) {
    throw InputError("cache_dir (" + folder_ + ") could not be created: " + ec.message());
  }
  const fs::path file = PathOf(key);
  const fs::path temp = TemporaryBeside(file);
  try {
    write(temp.string());
  } catch (const InputError&) {
    fs::remove(temp, ec);
    throw;
  }
  fs::rename(temp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw InputError("cache file (" + file.string() + ") could not be replaced: " + ec.message());
  }
}

}  // namespace ge
