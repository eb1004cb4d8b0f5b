#include "progress.h"

#include <unistd.h>

#include <cmath>

#include "ge/core/process_pool.h"

namespace ge::app {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%lld h %02lld m", s / 3600, s / 60 % 60);
  } else if (s >= 60) {
    std::snprintf(text, sizeof text, "%lld m %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld s", s);
  }
  return text;
}

ProgressDisplay::Mode ProgressDisplay::ModeFor(std::FILE* stream, bool quiet) {
  if (quiet) return Mode::kQuiet;
  return isatty(fileno(stream)) ? Mode::kBar : Mode::kLines;
}

ProgressDisplay::ProgressDisplay(Mode mode, std::FILE* stream,
                                 std::chrono::milliseconds line_period)
    : mode_(mode),
      stream_(stream),
      period_(mode == Mode::kBar ? std::chrono::milliseconds(250) : line_period) {
  if (mode_ != Mode::kQuiet) thread_ = std::thread([this] { Loop(); });
}

ProgressDisplay::~ProgressDisplay() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void ProgressDisplay::Begin(std::int64_t evaluations) {
  const std::lock_guard<std::mutex> lock(mutex_);
  evaluations_ = evaluations;
}

void ProgressDisplay::Skip() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++finished_;
}

pipeline::Progress* ProgressDisplay::StartEvaluation(const std::string& label) {
  const std::lock_guard<std::mutex> lock(mutex_);
  label_ = label;
  counters_.episodes_done = 0;
  counters_.episodes_total = 0;
  counters_.episodes_resumed = 0;
  evaluation_start_ = std::chrono::steady_clock::now();
  return &counters_;
}

void ProgressDisplay::EndEvaluation() {
  std::string line;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    simulated_before_ += counters_.episodes_done - counters_.episodes_resumed;
    ++finished_;
    ++evaluated_now_;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - evaluation_start_).count();
    char text[96];
    std::snprintf(text, sizeof text, ": %lld episodes, done in %s",
                  static_cast<long long>(counters_.episodes_done.load()),
                  FormatDuration(seconds).c_str());
    line =
        "[" + std::to_string(finished_) + "/" + std::to_string(evaluations_) + "] " + label_ + text;
    label_.clear();
  }
  if (mode_ == Mode::kLines) {
    std::fprintf(stream_, "%s\n", line.c_str());
    std::fflush(stream_);
  }
}

std::string ProgressDisplay::Line(std::chrono::steady_clock::time_point now) const {
  using Seconds = std::chrono::duration<double>;
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::int64_t done = counters_.episodes_done;
  const std::int64_t total = counters_.episodes_total;
  const bool running = !label_.empty() && finished_ < evaluations_;
  char head[64];
  std::snprintf(head, sizeof head, "[%lld/%lld] ",
                static_cast<long long>(std::min(finished_ + running, evaluations_)),
                static_cast<long long>(evaluations_));
  std::string line = head;
  if (!running) return line + "evaluations done";
  line += label_ + ": ";
  if (total == 0) return line + "sampling";

  const std::int64_t simulated = simulated_before_ + (done - counters_.episodes_resumed);
  const double elapsed = Seconds(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(simulated) / elapsed : 0;
  const double left = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
  // The next evaluations take as long as the finished ones did, or as this one will.
  const double per_evaluation =
      evaluated_now_ > 0
          ? Seconds(evaluation_start_ - start_).count() / static_cast<double>(evaluated_now_)
          : Seconds(now - evaluation_start_).count() + left;
  const double study_left =
      left + static_cast<double>(evaluations_ - finished_ - 1) * per_evaluation;
  char tail[160];
  std::snprintf(tail, sizeof tail, "%lld/%lld episodes, %.1f episodes/s, %s left (study: %s)",
                static_cast<long long>(done), static_cast<long long>(total), rate,
                FormatDuration(left).c_str(), FormatDuration(study_left).c_str());
  if (mode_ == Mode::kBar) {
    constexpr int kWidth = 20;
    const int filled = static_cast<int>(kWidth * done / std::max<std::int64_t>(total, 1));
    line += "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
  }
  return line + tail;
}

void ProgressDisplay::Print(bool final_line) {
  const std::string line = Line(std::chrono::steady_clock::now());
  if (mode_ == Mode::kBar) {
    std::fprintf(stream_, "\r%s\x1b[K%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stream_, "%s\n", line.c_str());
  }
  std::fflush(stream_);
}

void ProgressDisplay::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, period_, [this] { return closing_; })) {
    lock.unlock();
    {
      const std::lock_guard<std::mutex> hold(ForkLock());
      Print(false);
    }
    lock.lock();
  }
  lock.unlock();
  if (mode_ == Mode::kBar) Print(true);
}

}  // namespace ge::app
