#pragma once

// The offline HTML report (report.html): the summary, a 3-D viewer of each task's grasps per
// gripper, and replays of a few of them, in one file that needs no server and no network.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/pipeline/evaluation.h"
#include "ge/store/store.h"

namespace ge::app {

/// One evaluation the viewer shows: its run in the store and what it was run with.
struct ViewedRun {
  TaskSpec task;  // as simulated: a bin's fill picked (pipeline::SimulatedTask)
  GripperDesign gripper;
  pipeline::EvaluationOptions options;  // the run's seed and bin part, and the cache
  std::int64_t run{0};
};

/// Replays per verdict a page holds for each viewed run unless told otherwise (`--replays`).
inline constexpr int kDefaultReplaysPerVerdict = 1;

/// The page's object of one task: `summary` (a task object of report.json) with the scene
/// of the first viewed run and a view per viewed run: its grasps, coloured by verdict, and
/// the replays of its first `replays_per_verdict` grasps of each verdict.
nlohmann::ordered_json PageTask(const nlohmann::ordered_json& summary,
                                const std::vector<ViewedRun>& runs, const store::Store& db,
                                int replays_per_verdict);

/// The per-gripper summary of report.json's task object, for runs that are one seed each
/// (evaluate): `rows` in gripper order.
nlohmann::ordered_json SingleRunTaskSummary(const std::string& task,
                                            const nlohmann::ordered_json& rows);

/// A replay as the page animates it: its verdicts, note, planned approach (X_WG, 7 numbers
/// each), and per frame the time and the world pose of each body's mesh frame: the part, the
/// gripper's base (its box's centre), jaw 1, jaw 2, then the neighbours.
nlohmann::ordered_json ReplayJson(const pipeline::Replay& replay, const GripperDesign& gripper);

/// Writes `dir`/report.html around `tasks` (PageTask objects), whole or not at all.
void WriteHtmlReport(const std::filesystem::path& dir, const std::string& title,
                     const std::string& kind, const nlohmann::ordered_json& tasks,
                     const nlohmann::ordered_json& failed_tasks);

}  // namespace ge::app
