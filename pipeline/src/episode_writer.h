#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "ge/core/grasp.h"

namespace ge::store {
class Store;
}

namespace ge::pipeline::internal {

/// Commits finished episodes from a thread of its own. Whatever ends while a commit is in
/// flight goes into the next one (group commit), so that workers never wait on the disk
/// and a killed run loses at most the episodes of the last few milliseconds.
class EpisodeWriter {
 public:
  /// `store` may be null: then nothing is written. The store is used by the writer's
  /// thread only, until Finish() returns.
  EpisodeWriter(store::Store* store, std::int64_t run);
  EpisodeWriter(const EpisodeWriter&) = delete;
  EpisodeWriter& operator=(const EpisodeWriter&) = delete;
  ~EpisodeWriter();

  /// Thread-safe.
  void Add(const EpisodeRecord& episode);
  /// True once a commit has failed: start no more work, Finish() will throw.
  bool failed() const;
  /// Commits what is pending, stops the thread and rethrows the first commit error.
  void Finish();

 private:
  void Loop();

  store::Store* store_;
  std::int64_t run_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<EpisodeRecord> pending_;
  bool closing_{false};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ge::pipeline::internal
