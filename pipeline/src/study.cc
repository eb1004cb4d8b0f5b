#include "ge/pipeline/study.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "ge/core/error.h"
#include "ge/core/hash.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/run_json.h"

namespace ge::pipeline {
namespace {

// The shard's share of the study's evaluations, in the study's order.
std::vector<StudyItem> ShardItems(const StudySpec& study, const Shard& shard) {
  std::vector<StudyItem> mine;
  const std::vector<StudyItem> items = StudyItems(study);
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (static_cast<int>(i % shard.count) == shard.index - 1) mine.push_back(items[i]);
  }
  return mine;
}

}  // namespace

std::vector<StudyItem> StudyItems(const StudySpec& study) {
  std::vector<StudyItem> items;
  for (std::size_t t = 0; t < study.tasks.size(); ++t) {
    if (!study.tasks[t].locate_failure.empty()) continue;
    for (std::size_t g = 0; g < study.grippers.size(); ++g) {
      const int parts = study.tasks[t].bin ? BinTargets(study.tasks[t]) : 1;
      for (std::uint64_t seed : study.seeds) {
        for (int part = 0; part < parts; ++part) items.push_back({t, g, seed, part});
      }
    }
  }
  return items;
}

std::string FileDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  Fnv1a h;
  h.Add(bytes.data(), bytes.size());
  return Hex64(h.value());
}

nlohmann::ordered_json StudyIdentity(const StudySpec& study) {
  auto entries = [](const auto& items, const std::vector<std::string>& files) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < items.size(); ++i) {
      list.push_back({{"name", items[i].name}, {"file_digest", FileDigest(files[i])}});
    }
    return list;
  };
  nlohmann::ordered_json tasks = entries(study.tasks, study.task_files);
  for (std::size_t i = 0; i < study.tasks.size(); ++i) {
    const TaskSpec& task = study.tasks[i];
    if (task.bin && BinTargets(task) > 1) tasks[i]["bin_targets"] = BinTargets(task);
    if (!task.recording.empty()) {
      tasks[i]["template"] = task.template_name;
      tasks[i]["recording"] = task.recording;
      tasks[i]["recording_digest"] = FileDigest(task.recording);
    }
    if (!task.locate_failure.empty()) tasks[i]["locate_failure"] = task.locate_failure;
    // A scanned map is more input than the task file: the scan may change under it.
    const OccupancyMap& map = study.tasks[i].environment.map;
    if (map.empty()) continue;
    Fnv1a h;
    h.AddValue(map.resolution);
    for (const OccupancyMap::Cell& cell : map.cells) {
      h.Add(cell.centre.data(), 3 * sizeof(double));
      h.AddValue(cell.size);
    }
    tasks[i]["map_digest"] = Hex64(h.value());
  }
  nlohmann::ordered_json identity = {
      {"name", study.name},
      {"grippers", entries(study.grippers, study.gripper_files)},
      {"tasks", tasks},
      {"seeds", study.seeds},
      {"samples", study.samples ? nlohmann::ordered_json(*study.samples) : nullptr}};
  // Only when given, so that the stores of studies without it keep their identity.
  if (study.robustness) identity["robustness"] = *study.robustness;
  return identity;
}

void ClaimStore(store::Store* db, const std::string& path, const nlohmann::ordered_json& identity) {
  const std::optional<std::string> held = db->Meta("study");
  if (!held) {
    if (!db->Runs().empty()) ThrowInputError({path}, "holds runs that belong to no study");
    db->SetMeta("study", identity.dump());
    return;
  }
  const nlohmann::ordered_json theirs = nlohmann::ordered_json::parse(*held);
  if (theirs == identity) return;
  std::string differs;
  for (const auto& [key, value] : identity.items()) {
    if (!theirs.contains(key) || theirs[key] != value) {
      differs += (differs.empty() ? "" : ", ") + key;
    }
  }
  ThrowInputError({path}, "holds another study ('" + theirs.value("name", std::string("?")) +
                              "'; differs in: " + differs +
                              "); give this study its own --out folder");
}

store::RunInfo StudyRunInfo(const StudySpec& study, const StudyItem& item, int threads) {
  const TaskSpec& task = study.tasks[item.task];
  nlohmann::ordered_json settings = {{"task_file", study.task_files[item.task]},
                                     {"gripper_file", study.gripper_files[item.gripper]},
                                     {"seed", item.seed},
                                     {"threads", threads}};
  settings.update(GraspSettingsJson(task));
  settings["simulation"] = SimulationJson(task.simulation, EvaluationOptions().wrench);
  settings.update(ScoringSettingsJson(task));
  settings["map"] = MapJson(task);
  std::string name = task.name;
  if (task.bin && BinTargets(task) > 1) {
    name += " part " + std::to_string(item.bin_part + 1);
    settings["bin_part"] = item.bin_part;
  }
  return {"study", name, study.grippers[item.gripper].name, item.seed, settings.dump()};
}

bool SameEvaluation(const store::RunInfo& a, const store::RunInfo& b) {
  return a.kind == b.kind && a.task_file == b.task_file && a.gripper_file == b.gripper_file &&
         a.seed == b.seed;
}

StudyRunOutcome RunStudy(const StudySpec& study, store::Store* db, const StudyRunOptions& options) {
  const std::vector<StudyItem> mine = ShardItems(study, options.shard);
  StudyRunOutcome outcome;
  outcome.evaluations = static_cast<std::int64_t>(mine.size());
  const std::vector<store::RunRecord> stored = db->Runs();
  if (options.progress) options.progress->Begin(outcome.evaluations);
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (options.stop && *options.stop) {
      outcome.interrupted = true;
      break;
    }
    const StudyItem& item = mine[i];
    const store::RunInfo info = StudyRunInfo(study, item, options.threads);
    const auto it = std::find_if(stored.begin(), stored.end(), [&](const store::RunRecord& r) {
      return SameEvaluation(r.info, info);
    });
    if (it != stored.end() && it->status == store::RunStatus::kComplete) {
      ++outcome.already_complete;
      if (options.progress) options.progress->Skip();
      continue;
    }
    const std::int64_t run = it != stored.end() ? it->id : db->BeginRun(info);
    EvaluationOptions eval;
    eval.seed = item.seed;
    eval.bin_part = item.bin_part;
    eval.threads = options.threads;
    eval.cache_dir = options.cache_dir;
    eval.stop = options.stop;
    if (options.progress) {
      eval.progress = options.progress->StartEvaluation(info.task_file + " × " + info.gripper_file +
                                                        ", seed " + std::to_string(item.seed));
    }
    const Evaluation e =
        Evaluate(study.tasks[item.task], study.grippers[item.gripper], eval, db, run);
    if (!e.complete) {
      outcome.interrupted = true;
      break;
    }
    db->FinishRun(run, RunSummaryJson(e).dump());
    ++outcome.completed;
    if (options.progress) options.progress->EndEvaluation();
  }
  return outcome;
}

}  // namespace ge::pipeline
