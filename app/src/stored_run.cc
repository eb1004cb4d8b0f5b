#include "stored_run.h"

#include <optional>

#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/gripper_file.h"
#include "ge/core/parallel.h"
#include "ge/pipeline/bin_pick.h"
#include "ge/pipeline/study.h"
#include "ge/scene_capture/scene_capture.h"

namespace ge::app {
namespace {

using Json = nlohmann::ordered_json;

// The digest the study's identity holds for the task or gripper `name` ("" outside a study).
std::string IdentityDigest(const store::Store& db, const char* list, const std::string& name) {
  const std::optional<std::string> held = db.Meta("study");
  if (!held) return "";
  const Json identity = Json::parse(*held);  // a loop over a temporary's member would dangle
  for (const Json& entry : identity.at(list)) {
    if (entry.at("name") == name) return entry.at("file_digest");
  }
  return "";
}

}  // namespace

ViewedRun LoadStoredRun(const store::Store& db, const store::RunRecord& record) {
  const store::RunInfo& info = record.info;
  const Json settings = Json::parse(info.settings_json);
  const bool study = info.kind == "study";
  const std::string task_file =
      study ? settings.at("task_file").get<std::string>() : info.task_file;
  const std::string gripper_file =
      study ? settings.at("gripper_file").get<std::string>() : info.gripper_file;
  const std::string where = db.path() + ": run " + std::to_string(record.id);
  if (task_file == "built-in" || gripper_file == "built-in") {
    throw InputError(where + " is a built-in example: its scene is not in a file to load again");
  }
  ViewedRun v;
  const int bin_part = settings.value("bin_part", 0);
  // A bin's place is named "<task> part <k>"; a recording's task "<file's task>@<stem>".
  const std::string name = settings.contains("bin_part")
                               ? info.task_file.substr(0, info.task_file.rfind(" part "))
                               : info.task_file;
  for (const auto& [file, list, given] :
       {std::tuple{task_file, "tasks", name},
        std::tuple{gripper_file, "grippers", info.gripper_file}}) {
    const std::string digest = study ? IdentityDigest(db, list, given) : "";
    if (!digest.empty() && pipeline::FileDigest(file) != digest) {
      throw InputError(where + ": " + file + " has changed since the run (its digest differs)");
    }
  }
  TaskSpec task;
  if (study) {
    bool found = false;
    for (TaskSpec& t : ExpandRecordings(LoadTaskFile(task_file))) {
      if (t.name != name) continue;
      task = std::move(t);
      found = true;
    }
    if (!found) throw InputError(where + ": " + task_file + " holds no task " + name);
    scene::ResolveMap(&task, DefaultCacheDir());
  } else {
    task = scene::LoadSingleTask(task_file, DefaultCacheDir());
    task.planning.enabled = settings.value("approach", "planned") == "planned";
  }
  task.sampling.n = settings.at("sampling").at("n");  // a study's or a command line's override
  v.options.seed = info.seed;
  v.options.bin_part = bin_part;
  v.options.cache_dir = DefaultCacheDir();
  v.options.threads = HardwareThreads();
  v.task = pipeline::SimulatedTask(task, info.seed, bin_part, v.options.cache_dir);
  v.gripper = LoadGripperFile(gripper_file);
  v.run = record.id;
  return v;
}

}  // namespace ge::app
