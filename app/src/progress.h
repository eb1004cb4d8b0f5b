#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "ge/pipeline/study.h"

namespace ge::app {

/// Progress of a study on stderr: a bar redrawn in place on a terminal, a plain line every
/// `line_period` otherwise, or nothing. Shows the evaluation and the study done/total,
/// episodes per second and the time left for both.
class ProgressDisplay : public pipeline::StudyProgress {
 public:
  enum class Mode { kBar, kLines, kQuiet };
  /// kBar when `stream` is a terminal, else kLines; kQuiet when `quiet`.
  static Mode ModeFor(std::FILE* stream, bool quiet);

  ProgressDisplay(Mode mode, std::FILE* stream,
                  std::chrono::milliseconds line_period = std::chrono::seconds(10));
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;
  ~ProgressDisplay() override;

  void Begin(std::int64_t evaluations) override;
  void Skip() override;
  pipeline::Progress* StartEvaluation(const std::string& label) override;
  void EndEvaluation() override;

  /// The status text at `now` (public for the tests).
  std::string Line(std::chrono::steady_clock::time_point now) const;

 private:
  void Loop();
  void Print(bool final_line);

  Mode mode_;
  std::FILE* stream_;
  std::chrono::milliseconds period_;
  pipeline::Progress counters_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool closing_{false};
  std::string label_;
  std::int64_t evaluations_{0};
  std::int64_t finished_{0};          // evaluations done, skipped ones included
  std::int64_t simulated_before_{0};  // episodes simulated in earlier evaluations of this call
  std::int64_t evaluated_now_{0};     // evaluations run (not skipped) in this call
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
  std::chrono::steady_clock::time_point evaluation_start_{start_};
  std::thread thread_;
};

/// "1 h 02 m", "3 m 07 s", "12 s".
std::string FormatDuration(double seconds);

}  // namespace ge::app
