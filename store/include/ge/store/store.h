#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ge/core/grasp.h"

namespace ge::store {

/// Run kinds BeginRun accepts.
inline constexpr std::array<std::string_view, 3> kRunKinds{"sample", "evaluate", "study"};

/// Grasp databases WriteGraspStage and ReadGrasps accept (SPEC §2.1–2.3): the samples
/// and targets, the samples by the coverage filter, the targets by the prefilter, and the
/// held targets by the coverage filter (C's numerator). The outcome databases of SPEC §3
/// (successes, failures, …) are `episodes` rows selected by outcome.
inline constexpr std::array<std::string_view, 5> kGraspDatabases{
    "samples", "targets", "filtered_samples", "filtered_targets", "covered"};

/// The database of held targets after the coverage filter, written once the episodes are.
inline constexpr std::string_view kCoveredDatabase{"covered"};

/// The stage name FinishEpisodes records.
inline constexpr std::string_view kEpisodesStage{"episodes"};

/// A perturbed copy of one of a run's successes: copy k of n, episode.grasp_id the
/// success it moves.
struct PerturbedEpisode {
  std::int64_t copy{0};
  EpisodeRecord episode;
};

/// What a run was started with; stored verbatim.
struct RunInfo {
  std::string kind;                 // one of kRunKinds
  std::string task_file;            // as given on the command line
  std::string gripper_file;         // as given on the command line
  std::uint64_t seed{0};            // stored as its two's-complement int64 bit pattern
  std::string settings_json{"{}"};  // must be valid JSON (the schema checks json_valid)
};

enum class RunStatus { kRunning, kComplete };

/// A stored run, as Runs() lists it.
struct RunRecord {
  std::int64_t id{0};
  RunInfo info;
  RunStatus status{RunStatus::kRunning};
  std::string summary_json;  // what FinishRun recorded; "" while running
};

/// One written stage: its name, how many rows it holds, and how long it took.
struct StageInfo {
  std::string name;       // one of kGraspDatabases or kEpisodesStage
  std::int64_t count{0};  // rows in the stage's table
  double seconds{0};      // wall time the caller spent computing it (s)
};

/// The stage called `name` among `stages` (as Store::Stages lists them), or null.
inline const StageInfo* FindStage(const std::vector<StageInfo>& stages, std::string_view name) {
  for (const StageInfo& s : stages) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

/// The study's SQLite file (`study.sqlite`): runs and, per run, its grasp databases and
/// episodes. Each grasp database is written in one transaction together with its `stages`
/// row, so after a crash it is either listed with all its rows or absent. Episodes are
/// committed as they end (AppendEpisodes); the `episodes` stage row, written once all are
/// in, says the run's episodes are complete. The perturbed copies of its successes follow,
/// committed as they end too; the run's settings fix how many there are.
///
/// Errors: a path that is not (and cannot become) a gripper-eval store throws InputError;
/// any other SQLite failure throws std::runtime_error naming the file and SQLite's message,
/// including writing a stage the run already has and writing to a run that is not running.
/// Unknown run kinds and database names are caller bugs and fail GE_DEMAND.
///
/// Not thread-safe: give each thread its own Store. Several Stores (threads or processes)
/// may share one file; writers queue behind each other for up to a minute.
class Store {
 public:
  enum class Access { kReadWrite, kReadOnly };
  /// Opens `path`, creating the file and schema when missing or empty. Throws InputError
  /// naming `path` when it is not SQLite, is another application's database, or has a
  /// schema version this build does not read; such a file is left untouched. Read-only, the
  /// file must exist and be a store, and nothing is written in or beside it (a store on
  /// read-only media, or another user's, can be read); writing through it throws. A store
  /// whose write-ahead log is still beside it (its writer was stopped) needs the folder
  /// writable for that, and throws InputError saying so where it is not.
  static std::unique_ptr<Store> Open(const std::string& path, Access access = Access::kReadWrite);

  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  /// The file, as Open was given it: for messages.
  const std::string& path() const;
  ~Store();

  /// Adds a run with status 'running' and returns its id.
  std::int64_t BeginRun(const RunInfo& info);
  /// Marks a running run 'complete', stamps its finish time and records `summary_json`
  /// (valid JSON: what the run found beyond its rows, e.g. the sampler's counts).
  void FinishRun(std::int64_t run, const std::string& summary_json = "{}");
  RunStatus Status(std::int64_t run) const;
  /// Every run, by ascending id.
  std::vector<RunRecord> Runs() const;

  /// Writes a whole grasp database of `run` and its stage row atomically. Rotations are
  /// stored as unit quaternions with w >= 0.
  void WriteGraspStage(std::int64_t run, std::string_view database,
                       const std::vector<GraspRecord>& grasps, double seconds);
  /// Commits finished episodes of `run` in one transaction. The run must be running, its
  /// episodes stage not yet written, and no grasp id already recorded.
  void AppendEpisodes(std::int64_t run, const std::vector<EpisodeRecord>& episodes);
  /// Commits perturbed copies of `run`'s successes in one transaction; the run must be
  /// running and no copy number already recorded.
  void AppendPerturbed(std::int64_t run, const std::vector<PerturbedEpisode>& copies);
  /// Writes the stage row kEpisodesStage, counting the run's episodes: no more may follow.
  void FinishEpisodes(std::int64_t run, double seconds);

  /// The grasps of one database, by ascending id; empty if that stage is not written.
  std::vector<GraspRecord> ReadGrasps(std::int64_t run, std::string_view database) const;
  /// The episodes of `run`, by ascending grasp id. NaN figures read back as NaN.
  std::vector<EpisodeRecord> ReadEpisodes(std::int64_t run) const;
  /// The perturbed copies of `run`, by ascending copy number.
  std::vector<PerturbedEpisode> ReadPerturbed(std::int64_t run) const;
  /// The written stages of `run`, in the order they were written.
  std::vector<StageInfo> Stages(std::int64_t run) const;

  /// Facts about the whole store, such as which study it belongs to: set (or replace) one,
  /// read one (nullopt when never set).
  void SetMeta(std::string_view key, std::string_view value);
  std::optional<std::string> Meta(std::string_view key) const;

  /// Copies complete run `source_run` of the store file `source_path`, with its stages,
  /// grasps and episodes bit for bit, in one transaction; returns its id here. The source
  /// is only read (Access::kReadOnly). Throws InputError when that file is not a store or
  /// the run is missing or not complete.
  std::int64_t CopyRun(const std::string& source_path, std::int64_t source_run);

 private:
  class Impl;  // src/: owns the sqlite3 connection and its prepared statements
  explicit Store(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ge::store
