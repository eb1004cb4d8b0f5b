#include "html_report.h"

#include <array>
#include <cmath>
#include <map>
#include <string_view>

#include "ge/core/mesh.h"
#include "output.h"

namespace ge::app {

// The bytes of a file the build embedded (cmake/EmbedFiles.cmake).
std::string_view EmbeddedFile(std::string_view name);

namespace {

using Json = nlohmann::ordered_json;

// The page's verdicts, in the order of its legend: the outcomes, then each failure reason.
struct VerdictName {
  const char* name;
  const char* colour;
};
constexpr std::array<VerdictName, 10> kVerdicts{{{"success", "#2ca02c"},
                                                 {"interference", "#bcbd22"},
                                                 {"unstable", "#7f7f7f"},
                                                 {"missed", "#1f77b4"},
                                                 {"dropped", "#ff7f0e"},
                                                 {"slipped", "#9467bd"},
                                                 {"low_wrench", "#17becf"},
                                                 {"fixed_collision", "#d62728"},
                                                 {"blocked", "#8c564b"},
                                                 {"unreachable", "#e377c2"}}};

int VerdictIndex(const EpisodeRecord& e) {
  std::string_view name;
  switch (e.outcome) {
    case Outcome::kSuccess:
    case Outcome::kInterference:
    case Outcome::kUnstable:
      name = ToString(e.outcome);
      break;
    case Outcome::kFailure:
      name = ToString(e.reason);
      break;
  }
  for (std::size_t i = 0; i < kVerdicts.size(); ++i) {
    if (name == kVerdicts[i].name) return static_cast<int>(i);
  }
  return 2;  // a failure without a reason proper is none the store writes
}

// 10 um and 1e-5 of a unit quaternion are below what a viewer shows; the page is the smaller.
double Rounded(double x) { return std::round(x * 1e5) / 1e5; }

// A figure with four significant digits, null when undefined.
Json Figure(double x) {
  if (!std::isfinite(x)) return nullptr;
  if (x == 0) return 0.0;
  const double scale = std::pow(10.0, 3 - std::floor(std::log10(std::abs(x))));
  return std::round(x * scale) / scale;
}

void AppendPose(const Eigen::Isometry3d& X, Json* out) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  for (int i = 0; i < 3; ++i) out->push_back(Rounded(X.translation()[i]));
  for (double c : {q.w(), q.x(), q.y(), q.z()}) out->push_back(Rounded(c));
}

Json PoseJson(const Eigen::Isometry3d& X) {
  Json pose = Json::array();
  AppendPose(X, &pose);
  return pose;
}

Json MeshJson(const std::string& name, const TriangleMesh& mesh, const Eigen::Isometry3d& X,
              const char* frame) {
  Json vertices = Json::array(), triangles = Json::array();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    for (int i = 0; i < 3; ++i) vertices.push_back(Rounded(v[i]));
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int i = 0; i < 3; ++i) triangles.push_back(t[i]);
  }
  return {{"name", name}, {"vertices", vertices}, {"triangles", triangles}, {frame, PoseJson(X)}};
}

Json SceneJson(const TaskSpec& task) {
  Json neighbours = Json::array(), planes = Json::array(), boxes = Json::array(),
       meshes = Json::array(), cells = Json::array();
  for (std::size_t i = 0; i < task.neighbours.size(); ++i) {
    const Neighbour& n = task.neighbours[i];
    neighbours.push_back(
        MeshJson("neighbour " + std::to_string(i + 1), n.object.mesh, n.X_WN, "X_W"));
  }
  const Environment& env = task.environment;
  for (const Plane& p : env.planes) {
    const Eigen::Vector3d point = p.offset * p.normal;
    planes.push_back({{"name", "plane"},
                      {"point", {point.x(), point.y(), point.z()}},
                      {"normal", {p.normal.x(), p.normal.y(), p.normal.z()}}});
  }
  for (const Box& b : env.boxes) {
    boxes.push_back({{"name", "box"},
                     {"size", {b.size.x(), b.size.y(), b.size.z()}},
                     {"X_W", PoseJson(b.X_WB)}});
  }
  for (const StaticMesh& m : env.meshes) meshes.push_back(MeshJson(m.file, m.mesh, m.X_WM, "X_W"));
  for (const OccupancyMap::Cell& c : env.map.cells) {
    for (int i = 0; i < 3; ++i) cells.push_back(Rounded(c.centre[i]));
    cells.push_back(Rounded(c.size));
  }
  return {{"part", MeshJson(task.object.name, task.object.mesh, task.X_WO, "X_W")},
          {"neighbours", neighbours},
          {"planes", planes},
          {"boxes", boxes},
          {"meshes", meshes},
          {"voxels", {{"cells", cells}}}};
}

// The open gripper: its base, then jaw 1 and jaw 2, each mesh in its own frame.
Json GripperPartsJson(const GripperDesign& g) {
  const TriangleMesh jaw = JawMesh(g);
  return Json::array({MeshJson("base", MakeBoxMesh(BaseSize(g)), X_GBase(g), "X_G"),
                      MeshJson("jaw 1", jaw, X_GJ1(g, g.max_opening), "X_G"),
                      MeshJson("jaw 2", jaw, X_GJ2(g, g.max_opening), "X_G")});
}

// One run's grasps, columns of equal length, and the replays of a few per verdict.
Json ViewJson(const ViewedRun& v, const store::Store& db, int replays_per_verdict) {
  std::map<std::int64_t, EpisodeRecord> episodes;
  for (const EpisodeRecord& e : db.ReadEpisodes(v.run)) episodes[e.grasp_id] = e;
  Json ids = Json::array(), poses = Json::array(), widths = Json::array(), verdicts = Json::array(),
       epsilon = Json::array(), slip = Json::array(), interference = Json::array(),
       notes = Json::array();
  std::map<int, int> replayed;  // per verdict
  std::vector<std::int64_t> to_replay;
  for (const GraspRecord& g : db.ReadGrasps(v.run, "filtered_targets")) {
    const auto it = episodes.find(g.id);
    if (it == episodes.end()) continue;  // a run stopped early
    const EpisodeRecord& e = it->second;
    const int verdict = VerdictIndex(e);
    const bool simulated = e.reason != FailureReason::kUnreachable;
    ids.push_back(g.id);
    AppendPose(v.task.X_WO * g.X_OG, &poses);
    widths.push_back(Rounded(g.width));
    verdicts.push_back(verdict);
    epsilon.push_back(simulated ? Figure(e.epsilon) : nullptr);
    slip.push_back(simulated ? Figure(e.slip) : nullptr);
    interference.push_back(simulated ? Figure(e.interference) : nullptr);
    notes.push_back(e.note.empty() ? Json() : Json(e.note));
    if (replayed[verdict]++ < replays_per_verdict) to_replay.push_back(g.id);
  }
  Json replays = Json::array();
  if (!to_replay.empty()) {  // else no model to build
    for (const pipeline::Replay& r :
         pipeline::ReplayEpisodes(v.task, v.gripper, v.options, db, v.run, to_replay)) {
      replays.push_back(ReplayJson(r, v.gripper));
    }
  }
  return {{"gripper", v.gripper.name},
          {"seed", v.options.seed},
          {"grasps",
           {{"id", ids},
            {"X_WG", poses},
            {"width", widths},
            {"verdict", verdicts},
            {"epsilon", epsilon},
            {"slip", slip},
            {"interference", interference},
            {"note", notes}}},
          {"replays", replays}};
}

// A spread of report.json ({mean, sd, n}) as the page shows it: null when undefined.
Json PageSpread(const Json& s) {
  if (s.is_number()) return {{"mean", s}, {"sd", 0.0}};
  if (!s.is_object() || s.value("mean", Json()).is_null()) return nullptr;
  return {{"mean", s.at("mean")}, {"sd", s.at("sd")}};
}

Json PageGripper(const Json& g) {
  Json metrics = Json::object();
  for (const char* key :
       {"S", "C", "W", "W20", "robustness", "alignment", "stress_index", "volume_index", "Q"}) {
    metrics[key] = PageSpread(g.value(key, Json()));
  }
  Json counts = Json::object();
  for (const auto& [name, value] : g.at("counts").items()) {
    counts[name] = value.is_object() ? value.at("mean") : value;
  }
  return {{"name", g.at("gripper")},
          {"seeds", g.at("seeds")},
          {"metrics", metrics},
          {"counts", counts}};
}

// "</" would end the data's <script> element early.
std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

}  // namespace

Json ReplayJson(const pipeline::Replay& r, const GripperDesign& g) {
  const EpisodeTrajectory& t = r.trajectory;
  Json bodies = Json::array({"part", "gripper:0", "gripper:1", "gripper:2"});
  for (std::size_t k = 4; k < t.bodies.size(); ++k)
    bodies.push_back("neighbour:" + std::to_string(k - 4));
  Json frames = Json::array();
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    Json frame = Json::array({Rounded(t.times[f])});
    for (std::size_t k = 0; k < t.frames[f].size(); ++k) {
      AppendPose(k == 1 ? t.frames[f][k] * X_GBase(g) : t.frames[f][k], &frame);
    }
    frames.push_back(std::move(frame));
  }
  Json approach = Json::array();
  for (const PoseRecord& X_WG : r.replayed.approach) AppendPose(X_WG.Isometry(), &approach);
  return {{"grasp", r.stored.grasp_id},
          {"verdict", VerdictIndex(r.replayed)},
          {"stored_verdict", VerdictIndex(r.stored)},
          {"matches", r.matches},
          {"note", r.replayed.note},
          {"dt", kTrajectoryInterval},
          {"approach", approach},
          {"bodies", bodies},
          {"frames", frames}};
}

Json PageTask(const Json& summary, const std::vector<ViewedRun>& runs, const store::Store& db,
              int replays_per_verdict) {
  Json grippers = Json::array();
  for (const Json& g : summary.at("grippers")) grippers.push_back(PageGripper(g));
  Json task = {{"name", summary.at("task")},
               {"description", summary.contains("recordings") ? "mean over its recordings" : ""},
               {"grippers", grippers},
               {"separability", summary.at("separability").at("pairs")}};
  if (runs.empty()) return task;
  task["scene"] = SceneJson(runs.front().task);
  Json parts = Json::object(), views = Json::array();
  for (const ViewedRun& v : runs) {
    if (!parts.contains(v.gripper.name)) parts[v.gripper.name] = GripperPartsJson(v.gripper);
    views.push_back(ViewJson(v, db, replays_per_verdict));
  }
  task["gripper_parts"] = parts;
  task["views"] = views;
  return task;
}

Json SingleRunTaskSummary(const std::string& task, const Json& rows) {
  Json grippers = Json::array();
  for (const Json& row : rows) {
    Json g = row;
    g["seeds"] = 1;
    Json counts = Json::object();
    for (const auto& [name, value] : row.at("counts").items()) counts[name] = value;
    g["counts"] = counts;
    grippers.push_back(g);
  }
  return {{"task", task}, {"grippers", grippers}, {"separability", {{"pairs", Json::array()}}}};
}

void WriteHtmlReport(const std::filesystem::path& dir, const std::string& title,
                     const std::string& kind, const Json& tasks, const Json& failed_tasks) {
  Json verdicts = Json::array();
  for (const VerdictName& v : kVerdicts)
    verdicts.push_back({{"name", v.name}, {"colour", v.colour}});
  const Json data = {
      {"title", title},       {"kind", kind},   {"generated_by", "gripper-eval " GE_VERSION},
      {"verdicts", verdicts}, {"tasks", tasks}, {"failed_tasks", failed_tasks}};
  std::string page = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>";
  for (const char c : title) page += c == '<' ? "&lt;" : c == '&' ? "&amp;" : std::string(1, c);
  page += "</title>\n<style>\n";
  page += EmbeddedFile("report.css");
  page += "</style></head>\n<body><div id=\"ge-app\"></div>\n";
  page += "<script type=\"application/json\" id=\"ge-data\">";
  page += ScriptSafe(data.dump());
  page += "</script>\n";
  for (const char* script : {"three.min.js", "OrbitControls.js", "report.js"}) {
    page += "<script>\n";
    page += EmbeddedFile(script);
    page += "\n</script>\n";
  }
  page += "</body></html>\n";
  WriteFileAtomically(dir / "report.html", page);
}

}  // namespace ge::app
