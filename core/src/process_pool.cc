#include "ge/core/process_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ge/core/error.h"

namespace ge::internal {
namespace {

// What the workers share: the next item to hand out, and whether to start no more.
struct SharedState {
  std::atomic<std::int64_t> next;
  std::atomic<bool> stop;
};
static_assert(std::atomic<std::int64_t>::is_always_lock_free &&
                  std::atomic<bool>::is_always_lock_free,
              "atomics in shared memory must not need a lock");

// A frame on a worker's pipe: its header, then `size` bytes. An index below 0 carries an
// error message instead of a result.
struct FrameHeader {
  std::int64_t index;
  std::uint64_t size;
};
constexpr std::int64_t kInputErrorFrame = -1;
constexpr std::int64_t kOtherErrorFrame = -2;
constexpr int kPollMs = 20;

bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool WriteFrame(int fd, std::int64_t index, const void* data, std::size_t size) {
  std::string frame(sizeof(FrameHeader) + size, '\0');
  const FrameHeader header{index, size};
  std::memcpy(frame.data(), &header, sizeof header);
  std::memcpy(frame.data() + sizeof header, data, size);
  return WriteAll(fd, frame.data(), frame.size());
}

[[noreturn]] void RunChild(SharedState* shared, std::int64_t end, int fd, pid_t parent,
                           const std::function<void(std::int64_t, std::string*)>& compute) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(1);  // the parent died before the line above
  std::string result;
  std::int64_t error_kind = 0;
  std::string error;
  try {
    while (!shared->stop) {
      const std::int64_t i = shared->next.fetch_add(1);
      if (i >= end) break;
      compute(i, &result);
      if (!WriteFrame(fd, i, result.data(), result.size())) _exit(1);
    }
  } catch (const InputError& e) {
    error_kind = kInputErrorFrame;
    error = e.what();
  } catch (const std::exception& e) {
    error_kind = kOtherErrorFrame;
    error = e.what();
  } catch (...) {
    error_kind = kOtherErrorFrame;
    error = "a worker failed with an unknown exception";
  }
  if (error_kind != 0) {
    shared->stop = true;
    WriteFrame(fd, error_kind, error.data(), error.size());
    _exit(1);
  }
  _exit(0);
}

// One worker as the parent sees it: its process, the read end of its pipe, and the bytes
// read but not yet consumed.
struct Worker {
  pid_t pid{-1};
  int fd{-1};
  std::string pending;
};

// Consumes the whole frames at the front of w's bytes; the first error frame's kind and
// message go to *error.
void ConsumeFrames(Worker* w, const std::function<void(std::int64_t, std::string_view)>& consume,
                   std::optional<std::pair<std::int64_t, std::string>>* error) {
  std::size_t at = 0;
  for (;;) {
    FrameHeader header{};
    if (w->pending.size() - at < sizeof header) break;
    std::memcpy(&header, w->pending.data() + at, sizeof header);
    if (w->pending.size() - at - sizeof header < header.size) break;
    const char* body = w->pending.data() + at + sizeof header;
    if (header.index >= 0) {
      consume(header.index, std::string_view(body, header.size));
    } else if (!*error) {
      *error = {header.index, std::string(body, header.size)};
    }
    at += sizeof header + header.size;
  }
  w->pending.erase(0, at);
}

// Owns the workers: whatever way the parent leaves, no child is left running or unreaped.
class Workers {
 public:
  Workers() = default;
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;
  ~Workers() {
    for (Worker& w : list_) {
      if (w.fd >= 0) close(w.fd);
      if (w.pid > 0) {
        kill(w.pid, SIGKILL);
        waitpid(w.pid, nullptr, 0);
      }
    }
  }

  // Forks one more worker on the shared counter.
  void Start(SharedState* shared, std::int64_t end,
             const std::function<void(std::int64_t, std::string*)>& compute) {
    const pid_t parent = getpid();
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot open a worker's pipe");
    pid_t pid = 0;
    {
      const std::lock_guard<std::mutex> hold(ForkLock());
      pid = fork();
    }
    if (pid < 0) {
      close(fds[0]);
      close(fds[1]);
      throw std::runtime_error("cannot start a worker process");
    }
    if (pid == 0) {
      close(fds[0]);
      RunChild(shared, end, fds[1], parent, compute);
    }
    close(fds[1]);  // so that the pipe ends when the child does
    list_.push_back({pid, fds[0], {}});
  }

  // Consumes the workers' results until every pipe has ended, raising the shared stop flag
  // once `stop` says so; returns the first error a worker sent.
  std::optional<std::pair<std::int64_t, std::string>> Drain(
      SharedState* shared, const std::function<void(std::int64_t, std::string_view)>& consume,
      const std::function<bool()>& stop) {
    std::optional<std::pair<std::int64_t, std::string>> error;
    std::vector<pollfd> polled;
    for (;;) {
      polled.clear();
      for (const Worker& w : list_) {
        if (w.fd >= 0) polled.push_back({w.fd, POLLIN, 0});
      }
      if (polled.empty()) return error;
      if (stop()) shared->stop = true;
      if (poll(polled.data(), polled.size(), kPollMs) < 0 && errno != EINTR) {
        throw std::runtime_error("cannot wait for the workers");
      }
      for (Worker& w : list_) {
        const auto it = std::find_if(polled.begin(), polled.end(),
                                     [&](const pollfd& p) { return p.fd == w.fd; });
        if (w.fd < 0 || it == polled.end() || it->revents == 0) continue;
        char buffer[1 << 16];
        const ssize_t got = read(w.fd, buffer, sizeof buffer);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) {
          close(w.fd);
          w.fd = -1;
          continue;
        }
        w.pending.append(buffer, static_cast<std::size_t>(got));
        ConsumeFrames(&w, consume, &error);
      }
    }
  }

  // Waits for every worker to end; says how the first one that failed ended, or "".
  std::string Reap() {
    std::string died;
    for (Worker& w : list_) {
      int status = 0;
      waitpid(w.pid, &status, 0);
      w.pid = -1;
      if (died.empty() && WIFSIGNALED(status)) {
        died = "a worker process died of signal " + std::to_string(WTERMSIG(status));
      } else if (died.empty() && WEXITSTATUS(status) != 0) {
        died = "a worker process could not send its results";
      }
    }
    return died;
  }

 private:
  std::vector<Worker> list_;
};

// The shared state, in an anonymous shared mapping that the children inherit.
class SharedMapping {
 public:
  SharedMapping() {
    void* p = mmap(nullptr, sizeof(SharedState), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS,
                   -1, 0);
    if (p == MAP_FAILED) throw std::runtime_error("cannot map the workers' shared state");
    state_ = new (p) SharedState{};
  }
  SharedMapping(const SharedMapping&) = delete;
  SharedMapping& operator=(const SharedMapping&) = delete;
  ~SharedMapping() { munmap(state_, sizeof(SharedState)); }
  SharedState* get() const { return state_; }

 private:
  SharedState* state_;
};

}  // namespace

void ForkedFor(std::int64_t begin, std::int64_t end, int workers,
               const std::function<void(std::int64_t, std::string*)>& compute,
               const std::function<void(std::int64_t, std::string_view)>& consume,
               const std::function<bool()>& stop) {
  const std::int64_t n = end - begin;
  if (n <= 0) return;
  const int count = static_cast<int>(std::min<std::int64_t>(std::max(workers, 1), n));
  if (count == 1) {
    std::string result;
    for (std::int64_t i = begin; i < end && !stop(); ++i) {
      compute(i, &result);
      consume(i, result);
    }
    return;
  }

  const SharedMapping mapping;
  SharedState* shared = mapping.get();
  shared->next = begin;
  shared->stop = stop();
  Workers children;
  for (int k = 0; k < count; ++k) children.Start(shared, end, compute);
  const std::optional<std::pair<std::int64_t, std::string>> error =
      children.Drain(shared, consume, stop);
  const std::string died = children.Reap();
  if (error && error->first == kInputErrorFrame) throw InputError(error->second);
  if (error) throw std::runtime_error(error->second);
  if (!died.empty()) throw std::runtime_error(died);
}

}  // namespace ge::internal

namespace ge {

std::mutex& ForkLock() {
  static std::mutex lock;
  return lock;
}

}  // namespace ge
