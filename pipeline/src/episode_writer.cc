#include "episode_writer.h"

#include "ge/core/process_pool.h"
#include "ge/store/store.h"

namespace ge::pipeline::internal {

EpisodeWriter::EpisodeWriter(store::Store* store, std::int64_t run) : store_(store), run_(run) {}

EpisodeWriter::~EpisodeWriter() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void EpisodeWriter::Add(const EpisodeRecord& episode) {
  if (!store_) return;
  // Started with the first episode: by then the worker processes are forked, and none is
  // forked while a thread of ours is being set up.
  if (!thread_.joinable()) thread_ = std::thread([this] { Loop(); });
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_.push_back(episode);
  }
  wake_.notify_one();
}

bool EpisodeWriter::failed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return error_ != nullptr;
}

void EpisodeWriter::Finish() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  thread_.join();
  if (error_) std::rethrow_exception(error_);
}

void EpisodeWriter::Loop() {
  std::vector<EpisodeRecord> batch;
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
        store_->AppendEpisodes(run_, batch);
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

}  // namespace ge::pipeline::internal
