// libFuzzer targets, one per reader of outside data: each executable is this file with
// GE_FUZZ_READER set to the reader's name (fuzz/CMakeLists.txt). An input is written to a
// file, which the reader reads as a user's file; it must return or throw InputError.
// Anything else (another exception, a crash, a sanitizer's report, too much memory or
// time) is a finding. Run them with scripts/fuzz.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "ge/core/design_space.h"
#include "ge/core/error.h"
#include "ge/core/gripper_file.h"
#include "ge/core/mesh_io.h"
#include "ge/core/object_model.h"
#include "ge/core/occupancy_map.h"
#include "ge/core/study_spec.h"
#include "ge/core/task_spec.h"
#include "ge/scene_capture/scene_capture.h"
#include "ge/store/store.h"

namespace {

struct Reader {
  std::string extension;  // of the file the input is written to
  std::function<void(const std::string& path)> read;
};

void ReadStore(const std::string& path) {
  const std::unique_ptr<ge::store::Store> store = ge::store::Store::Open(path);
  for (const ge::store::RunRecord& run : store->Runs()) {
    store->Stages(run.id);
    store->ReadEpisodes(run.id);
    for (std::string_view database : ge::store::kGraspDatabases)
      store->ReadGrasps(run.id, database);
  }
}

// The principal point at the corner lies in every image: any size is back-projected.
void ReadDepth(const std::string& path) {
  ge::scene::ReadDepthImage(path, ge::CameraIntrinsics{525, 525, 0, 0});
}

const std::map<std::string, Reader>& Readers() {
  static const std::map<std::string, Reader> readers = {
      {"task", {".yaml", [](const std::string& p) { ge::LoadTaskFile(p); }}},
      {"gripper", {".yaml", [](const std::string& p) { ge::LoadGripperFile(p); }}},
      {"object", {".yaml", [](const std::string& p) { ge::LoadObjectFile(p); }}},
      {"study", {".yaml", [](const std::string& p) { ge::LoadStudyFile(p); }}},
      {"space", {".yaml", [](const std::string& p) { ge::LoadDesignSpace(p); }}},
      {"intrinsics", {".yaml", [](const std::string& p) { ge::LoadIntrinsicsFile(p); }}},
      {"mesh_stl", {".stl", [](const std::string& p) { ge::LoadMesh(p, {}, nullptr); }}},
      {"mesh_obj", {".obj", [](const std::string& p) { ge::LoadMesh(p, {}, nullptr); }}},
      {"mesh_ply", {".ply", [](const std::string& p) { ge::LoadMesh(p, {}, nullptr); }}},
      {"cloud_pcd", {".pcd", [](const std::string& p) { ge::scene::ReadCloud(p); }}},
      {"cloud_ply", {".ply", [](const std::string& p) { ge::scene::ReadCloud(p); }}},
      {"depth_png", {".png", ReadDepth}},
      {"depth_tiff", {".tiff", ReadDepth}},
      {"depth_exr", {".exr", ReadDepth}},
      {"octomap", {".bt", [](const std::string& p) { ge::scene::SceneMap::Load(p); }}},
      {"store", {".sqlite", ReadStore}},
  };
  return readers;
}

// The input's file: one per process, in the temp folder.
std::string InputPath(const std::string& extension) {
  return (std::filesystem::temp_directory_path() /
          ("ge-fuzz-" + std::to_string(::getpid()) + extension))
      .string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Reader& reader = Readers().at(GE_FUZZ_READER);
  static const std::string path = InputPath(reader.extension);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  // A store leaves its journal and write-ahead log beside it.
  for (const char* suffix : {"-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
  try {
    reader.read(path);
  } catch (const ge::InputError&) {
  }
  return 0;
}
