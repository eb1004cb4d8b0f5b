#pragma once

// Makes files and folders unwritable for as long as it lives, for the tests that check a
// store is only read. chattr +i holds even against root (the tests run as root in CI);
// chmod a-w is the fallback, which root ignores: ok() says whether it took.

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ge::testing {

class ReadOnlyFiles {
 public:
  // Folders first or last does not matter; `paths` must exist.
  explicit ReadOnlyFiles(std::vector<std::string> paths) : paths_(std::move(paths)) {
    immutable_ = Run("chattr +i");
    if (!immutable_) {
      for (const std::string& p : paths_) chmod(p.c_str(), Mode(p) & ~0222u);
    }
    ok_ = !Writable();
  }
  ReadOnlyFiles(const ReadOnlyFiles&) = delete;
  ReadOnlyFiles& operator=(const ReadOnlyFiles&) = delete;
  ~ReadOnlyFiles() {
    if (immutable_) Run("chattr -i");
    for (const std::string& p : paths_) chmod(p.c_str(), Mode(p) | 0200u);
  }
  // False: this user can still write them (root without chattr).
  bool ok() const { return ok_; }

 private:
  bool Run(const std::string& command) const {
    std::string line = command;
    for (const std::string& p : paths_) line += " '" + p + "'";
    return std::system((line + " 2>/dev/null").c_str()) == 0;
  }
  static unsigned Mode(const std::string& path) {
    struct stat s {};
    stat(path.c_str(), &s);
    return s.st_mode & 07777u;
  }
  // Can a file be appended to, or one be made in a folder?
  bool Writable() const {
    for (const std::string& p : paths_) {
      const std::filesystem::path probe = std::filesystem::is_directory(p)
                                              ? std::filesystem::path(p) / ".probe"
                                              : std::filesystem::path(p);
      const bool existed = std::filesystem::exists(probe);
      if (std::ofstream(probe, std::ios::app)) {
        if (!existed) std::filesystem::remove(probe);
        return true;
      }
    }
    return false;
  }

  std::vector<std::string> paths_;
  bool immutable_{false};
  bool ok_{false};
};

}  // namespace ge::testing
