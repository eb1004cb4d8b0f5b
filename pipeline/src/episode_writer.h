#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "ge/core/process_pool.h"

namespace ge::pipeline::internal {

/// Commits finished episodes (or their perturbed copies: any Item) from a thread of its
/// own. Whatever ends while a commit is in flight goes into the next one (group commit), so
/// that workers never wait on the disk and a killed run loses at most the episodes of the
/// last few milliseconds.
template <typename Item>
class EpisodeWriter {
 public:
  using Commit = std::function<void(const std::vector<Item>&)>;

  /// `commit` may be empty: then nothing is written. It runs on the writer's thread only,
  /// until Finish() returns.
  explicit EpisodeWriter(Commit commit) : commit_(std::move(commit)) {}
  EpisodeWriter(const EpisodeWriter&) = delete;
  EpisodeWriter& operator=(const EpisodeWriter&) = delete;
  ~EpisodeWriter() {
    if (!thread_.joinable()) return;
    Close();
    thread_.join();
  }

  /// Thread-safe.
  void Add(const Item& item) {
    if (!commit_) return;
    // Started with the first item: by then the worker processes are forked, and none is
    // forked while a thread of ours is being set up.
    if (!thread_.joinable()) thread_ = std::thread([this] { Loop(); });
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      pending_.push_back(item);
    }
    wake_.notify_one();
  }

  /// True once a commit has failed: start no more work, Finish() will throw.
  bool failed() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return error_ != nullptr;
  }

  /// Commits what is pending, stops the thread and rethrows the first commit error.
  void Finish() {
    if (!thread_.joinable()) return;
    Close();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    wake_.notify_one();
  }

  void Loop() {
    std::vector<Item> batch;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return closing_ || !pending_.empty(); });
      if (pending_.empty()) return;  // closing, and everything is committed
      batch.swap(pending_);
      lock.unlock();
      std::exception_ptr error;
      if (!error_) {
        const std::lock_guard<std::mutex> hold(ForkLock());
        try {
          commit_(batch);
        } catch (...) {
          error = std::current_exception();
        }
      }
      {
        const std::lock_guard<std::mutex> hold(ForkLock());
        batch.clear();
      }
      lock.lock();
      if (error && !error_) error_ = error;
    }
  }

  Commit commit_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Item> pending_;
  bool closing_{false};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ge::pipeline::internal
