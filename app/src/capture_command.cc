#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "ge/core/error.h"
#include "ge/core/geometry.h"
#include "ge/scene_capture/scene_capture.h"
#include "run_options.h"

namespace ge::app {
namespace {

struct CaptureOptions {
  std::string task;
  std::string cloud;
  std::string depth;
  std::string intrinsics;
  std::vector<double> camera_pose;  // x y z (m) roll pitch yaw (deg)
  double resolution{0};             // m, when given
  CLI::Option* resolution_option{nullptr};
  std::string out;
  std::string picture;  // the located parts drawn over the recording (a depth image's camera)
  std::string colour;   // the image to draw on: default the depth image, in grey
};

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

std::string Millimetres(double metres) { return Number(1e3 * metres) + " mm"; }

// The task's capture settings (or the defaults), with the scan named on the command line.
CaptureSettings SettingsFor(const CaptureOptions& options, const TaskSpec& task) {
  CaptureSettings s = task.environment.capture.value_or(CaptureSettings());
  if (!options.cloud.empty() || !options.depth.empty()) {
    s.cloud = options.cloud;
    s.depth = options.depth;
    s.intrinsics = options.intrinsics;
  }
  if (s.cloud.empty() == s.depth.empty()) {
    ThrowInputError({"command line"},
                    "capture needs --cloud FILE or --depth FILE --intrinsics FILE (or a task "
                    "whose environment.capture names one)");
  }
  if (!s.depth.empty() && s.intrinsics.empty()) {
    ThrowInputError({"command line"}, "--depth needs --intrinsics FILE (fx, fy, cx, cy)");
  }
  if (!options.camera_pose.empty()) {
    const std::vector<double>& p = options.camera_pose;
    s.X_AS = PoseFromXyzRpy({p[0], p[1], p[2]}, M_PI / 180 * Eigen::Vector3d(p[3], p[4], p[5]));
  }
  // The task's settings were checked as it loaded; what the command line changes is checked
  // here, before Capture demands valid settings.
  if (options.resolution_option->count() > 0) {
    s.resolution = options.resolution;
    try {
      s.ValidateOrThrow();
    } catch (const InputError& e) {
      ThrowInputError({"command line"}, "--resolution: " + std::string(e.what()));
    }
  }
  return s;
}

void PrintStage(const char* stage, std::int64_t kept, const std::string& note = "") {
  std::printf("  %-22s %9lld%s%s\n", stage, static_cast<long long>(kept), note.empty() ? "" : "  ",
              note.c_str());
}

void PrintReport(const CaptureSettings& s, const scene::CaptureReport& r) {
  PrintStage("points in", r.points_in);
  PrintStage("finite", r.finite);
  PrintStage("in the crop box", r.cropped, s.crop ? "" : "(no crop box)");
  PrintStage("voxel grid", r.downsampled,
             s.voxel_size > 0 ? Millimetres(s.voxel_size) + " cells" : "(none)");
  PrintStage("outliers removed", r.inliers,
             s.outlier_neighbours > 0 ? "kept, " + std::to_string(s.outlier_neighbours) +
                                            " neighbours, " + Number(s.outlier_stddev) + " sd"
                                      : "(none)");
  if (!s.level) {
    std::printf("  %-22s %9s  (levelling off)\n", "plane", "-");
  } else if (!r.plane_found) {
    std::printf("  %-22s %9s  no dominant plane: the scan is not levelled\n", "plane", "-");
  } else {
    const Eigen::Vector3d& n = r.plane_normal_A;
    char note[160];
    std::snprintf(note, sizeof note,
                  "inliers; normal (%.3f, %.3f, %.3f), offset %.3f m in the scan frame; "
                  "levelled to z = 0",
                  n.x(), n.y(), n.z(), r.plane_offset_A);
    PrintStage("plane", r.plane_inliers, note);
  }
  PrintStage("on object/neighbours", r.removed_parts, "removed");
  PrintStage("ray-inserted", r.inserted);
  const Eigen::Vector3d& o = r.sensor_origin_W;
  char note[160];
  std::snprintf(note, sizeof note, "occupied at %s (%lld free); sensor at (%.3f, %.3f, %.3f) m",
                Millimetres(s.resolution).c_str(), static_cast<long long>(r.free_voxels), o.x(),
                o.y(), o.z());
  PrintStage("map voxels", r.occupied_voxels, note);
}

// The located parts' boxes (a registered part's: its mesh's bounds) drawn through the depth
// camera `k` over `colour`, or over the depth image itself: the target red, others orange.
void DrawLocated(const std::vector<LocatedPart>& located, const TriangleMesh& part,
                 const scene::LevelledScan& levelled, const scene::Scan& scan,
                 const CaptureSettings& settings, const CaptureOptions& options) {
  if (settings.depth.empty()) {
    ThrowInputError({"command line"}, "--picture draws through a depth camera: give a depth image");
  }
  const std::string& background = options.colour.empty() ? settings.depth : options.colour;
  cv::Mat image = cv::imread(background, cv::IMREAD_UNCHANGED);
  if (image.empty()) ThrowInputError({background}, "unreadable image");
  if (image.depth() != CV_8U) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(image, &lo, &hi);
    image.convertTo(image, CV_8U, hi > 0 ? 255.0 / hi : 1.0);
  }
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  const CameraIntrinsics k = LoadIntrinsicsFile(settings.intrinsics);
  const Eigen::Isometry3d X_SW = scan.X_AS.inverse() * levelled.report.X_WA.inverse();
  for (std::size_t i = 0; i < located.size(); ++i) {
    const LocatedPart& p = located[i];
    const Eigen::AlignedBox3d box =
        p.shape == "box" ? Eigen::AlignedBox3d(-p.size / 2, p.size / 2) : part.Bounds();
    std::vector<cv::Point> corners;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d q =
          X_SW * p.X_WO * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      corners.emplace_back(static_cast<int>(std::lround(k.fx * q.x() / q.z() + k.cx)),
                           static_cast<int>(std::lround(k.fy * q.y() / q.z() + k.cy)));
    }
    const cv::Scalar colour = i == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 160, 255);
    for (int a = 0; a < 8; ++a) {
      for (int b : {a | 1, a | 2, a | 4}) {
        if (b != a) cv::line(image, corners[a], corners[b], colour, 2, cv::LINE_AA);
      }
    }
  }
  if (!cv::imwrite(options.picture, image)) {
    ThrowInputError({options.picture}, "cannot be written");
  }
  std::printf("-> %s\n", options.picture.c_str());
}

void RunCapture(const CaptureOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  TaskSpec task = LoadTaskFile(options.task);
  // A scan named on the command line replaces the task's, and any glob of recordings.
  const bool named = !options.cloud.empty() || !options.depth.empty();
  if (named && task.environment.capture) task.environment.capture->recordings.clear();
  task = SingleRecording(task);
  const CaptureSettings settings = SettingsFor(options, task);
  const scene::Scan scan = scene::ReadScan(settings);
  std::printf("capture of %s for task %s\n", scan.source.c_str(), task.name.c_str());
  scene::LevelledScan levelled = scene::CleanAndLevel(scan, settings);
  if (task.locate) {
    scene::PlaceLocatedParts(scene::LocateParts(*task.locate, task.object.mesh, &levelled), &task);
    PrintLocated(task.located);
  }
  if (!options.picture.empty()) {
    if (!task.locate) ThrowInputError({options.task}, "--picture draws what locate: finds");
    DrawLocated(task.located, task.object.mesh, levelled, scan, settings, options);
  }
  scene::CaptureReport report;
  const scene::SceneMap map =
      scene::Capture(std::move(levelled), settings, scene::TaskParts(task), &report);
  PrintReport(settings, report);
  map.Save(options.out);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("-> %s (%.1f s)\n", options.out.c_str(), seconds);
}

}  // namespace

void AddCaptureCommand(CLI::App* app) {
  auto options = std::make_shared<CaptureOptions>();
  CLI::App* cmd = app->add_subcommand(
      "capture",
      "Turn a scanned cell (a point cloud, or a depth image with its intrinsics) into an "
      "OctoMap .bt for a task: clean, level on the dominant plane, remove the task's own "
      "parts, ray-insert");
  cmd->add_option("--task", options->task,
                  "task file (YAML): its object and neighbours are removed from the scan, "
                  "and its environment.capture settings are used")
      ->required();
  cmd->add_option("--cloud", options->cloud, "point cloud (.pcd or .ply)");
  cmd->add_option("--depth", options->depth,
                  "depth image: 16-bit PNG in mm, or 32-bit float EXR/TIFF in m");
  cmd->add_option("--intrinsics", options->intrinsics, "YAML file of fx, fy, cx, cy (pixels)");
  cmd->add_option("--camera-pose", options->camera_pose,
                  "the sensor in the scan frame: x y z (m) roll pitch yaw (deg)")
      ->expected(6);
  options->resolution_option =
      cmd->add_option("--resolution", options->resolution,
                      "the map's finest cell in m (default: the task's, else 0.005)");
  cmd->add_option("--out", options->out, "the map to write (.bt)")->required();
  cmd->add_option("--picture", options->picture,
                  "PNG: the parts the task's locate: found, drawn as boxes through the depth "
                  "camera (the target red, the others orange)");
  cmd->add_option("--colour", options->colour,
                  "the image --picture draws on, registered with the depth image (default: "
                  "the depth image in grey)");
  cmd->callback([options] { RunCapture(*options); });
}

}  // namespace ge::app
