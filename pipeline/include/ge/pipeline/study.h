#pragma once

// Running a study: its identity in the store, its evaluations, shards and resumption.

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ge/core/study_spec.h"
#include "ge/pipeline/evaluation.h"
#include "ge/store/store.h"

namespace ge::pipeline {

/// Shard K of N: the study's evaluations whose index i satisfies i % N == K - 1.
struct Shard {
  int index{1};  // 1 .. count
  int count{1};
};

/// One evaluation of a study: indices into the spec's tasks and grippers, and a seed (a
/// bin's fill); for a bin that picks more than its top part, the target's place from the top.
struct StudyItem {
  std::size_t task{0};
  std::size_t gripper{0};
  std::uint64_t seed{0};
  int bin_part{0};
};

/// Every evaluation, task by task, gripper by gripper, seed by seed, part by part: the order
/// shards, reports and the progress display use.
std::vector<StudyItem> StudyItems(const StudySpec& study);

/// The digest of a file's bytes as a study's identity holds it (16 hex digits).
std::string FileDigest(const std::string& path);

/// What makes two stores hold the same study: the names and file contents (digests) of its
/// grippers and tasks, its seeds and overrides. Paths are left out, so shards run from
/// other folders still merge.
nlohmann::ordered_json StudyIdentity(const StudySpec& study);

/// Records `identity` in a store that has none, or checks that the store holds that study;
/// throws InputError naming `path` otherwise (and writes nothing).
void ClaimStore(store::Store* db, const std::string& path, const nlohmann::ordered_json& identity);

/// The run of `item` in a study store: kind "study", and the task's and gripper's names in
/// the task_file and gripper_file columns (a study keeps them unique). A bin task that picks
/// each part is named "<task> part <k>", k from 1 at the top: each place is scored over fills.
store::RunInfo StudyRunInfo(const StudySpec& study, const StudyItem& item, int threads);
bool SameEvaluation(const store::RunInfo& a, const store::RunInfo& b);

/// What RunStudy tells a progress display, from the calling thread, in the order
/// Begin, then per evaluation Skip or StartEvaluation ... EndEvaluation.
class StudyProgress {
 public:
  virtual ~StudyProgress() = default;
  virtual void Begin(std::int64_t evaluations) = 0;
  /// An evaluation found complete in the store.
  virtual void Skip() = 0;
  /// Returns the counters the evaluation's worker threads update, valid until EndEvaluation.
  virtual Progress* StartEvaluation(const std::string& label) = 0;
  virtual void EndEvaluation() = 0;
};

struct StudyRunOptions {
  int threads{1};
  Shard shard;
  const std::atomic<bool>* stop{nullptr};
  StudyProgress* progress{nullptr};  // may be null
  std::string cache_dir;
};

struct StudyRunOutcome {
  std::int64_t evaluations{0};       // in this shard
  std::int64_t already_complete{0};  // found complete in the store
  std::int64_t completed{0};         // finished by this call
  bool interrupted{false};
};

/// Runs the shard's evaluations that the store does not hold complete, resuming any it
/// holds unfinished. Each finished episode is committed as it ends.
StudyRunOutcome RunStudy(const StudySpec& study, store::Store* db, const StudyRunOptions& options);

}  // namespace ge::pipeline
