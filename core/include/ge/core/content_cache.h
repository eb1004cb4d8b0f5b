#pragma once

// A folder of results that are slow to compute (convex decompositions, captured maps), each
// stored in one file named by a 64-bit digest of everything the result depends on. The
// callers compute the digest (Fnv1a) and own their file formats; the cache owns where the
// files live, how they are written and what a failure means.
//
// Error policy, the same for every kind of entry:
// - reading never fails: a missing, unreadable, truncated or corrupt entry is a miss, and
//   the caller's next Write replaces it;
// - writing throws InputError naming the folder when it cannot be created
//   ("cache_dir (<folder>) could not be created: ..."), or naming the file when it cannot be
//   written: a cache folder that does not work is a setting to fix ($GE_CACHE_DIR), not a
//   reason to recompute silently on every run.
// Writes go to a temporary file in the same folder, unique per process, thread and call,
// which is then renamed over the entry, so concurrent writers (threads or processes) leave
// one whole entry and a reader sees either no entry or a whole one.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace ge {

/// The cache folder: $GE_CACHE_DIR, else $XDG_CACHE_HOME/gripper-eval (if absolute), else
/// $HOME/.cache/gripper-eval, else gripper-eval-cache under the system temp folder.
std::string DefaultCacheDir();

/// How one kind of entry is named: <root>/<folder>/<prefix><16 hex digits><extension>.
struct CacheEntryName {
  std::string folder;     // under the cache root; "" for the root itself
  std::string prefix;     // e.g. "decomposition-"
  std::string extension;  // with its dot, e.g. ".bin"
};

/// One kind of entry in a cache folder. Cheap to make; touches the disk only when read or
/// written, and creates its folder on the first Write.
class ContentCache {
 public:
  /// `root` "" disables the cache: nothing is ever found and Write does nothing.
  ContentCache(const std::string& root, CacheEntryName name);

  bool enabled() const { return !folder_.empty(); }
  /// The file that holds `key`'s entry; "" when disabled.
  std::string PathOf(std::uint64_t key) const;

  /// The entry's bytes; nullopt when disabled, missing or unreadable.
  std::optional<std::string> Read(std::uint64_t key) const;
  /// Hands the entry's path to `parse` when the entry exists; an InputError from `parse`
  /// (a corrupt entry) is a miss. Returns whether `parse` ran and returned.
  bool ReadFile(std::uint64_t key, const std::function<void(const std::string& path)>& parse) const;

  /// Stores `bytes` as `key`'s entry, atomically. Throws InputError (see the policy above).
  void Write(std::uint64_t key, std::string_view bytes) const;
  /// Stores the file that `write` makes at the path it is given (a temporary in the entry's
  /// folder), atomically; an InputError from `write` is rethrown after the temporary is
  /// removed. For formats whose library writes to a path.
  void WriteFile(std::uint64_t key,
                 const std::function<void(const std::string& path)>& write) const;

 private:
  std::string folder_;
  CacheEntryName name_;
};

}  // namespace ge
