// `gripper-eval scene`: a picture of a task's scene, so that a user can see a pile (or a
// placed part) before trusting its numbers.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "ge/collision/ray_caster.h"
#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/pipeline/bin_pick.h"
#include "run_options.h"

namespace ge::app {
namespace {

// Colours (BGR) by role.
const cv::Vec3b kTarget(60, 60, 210);
const cv::Vec3b kNeighbour(170, 130, 90);
const cv::Vec3b kFixed(190, 190, 190);
const cv::Vec3b kBackground(255, 255, 255);

// Every surface of the scene but its planes, in the world, with its body per triangle.
struct SceneMesh {
  struct Body {
    cv::Vec3b colour;
    Eigen::Vector3d centre;
    bool fixed{false};
  };
  TriangleMesh mesh;
  std::vector<int> body;  // per triangle
  std::vector<Body> bodies;

  void Add(const TriangleMesh& part, const Eigen::Isometry3d& X_W, const cv::Vec3b& colour) {
    bodies.push_back({colour, X_W * part.Bounds().center(), colour == kFixed});
    mesh.Append(part, X_W);
    body.resize(mesh.triangles.size(), static_cast<int>(bodies.size()) - 1);
  }
};

SceneMesh BuildSceneMesh(const TaskSpec& task) {
  SceneMesh scene;
  for (const Box& box : task.environment.boxes) scene.Add(MakeBoxMesh(box.size), box.X_WB, kFixed);
  for (const StaticMesh& m : task.environment.meshes) scene.Add(m.mesh, m.X_WM, kFixed);
  for (const Neighbour& n : task.neighbours) scene.Add(n.object.mesh, n.X_WN, kNeighbour);
  scene.Add(task.object.mesh, task.X_WO, kTarget);
  return scene;
}

// An orthographic view along `look` (unit), image right along `right`, image up along
// right x look, of the scene's bounds at `pixel` metres per pixel; lit from the viewer's
// upper left, each body outlined. Fixed bodies on the viewer's side of the scene's centre
// are cut away, so that a bin's near wall does not hide its pile.
cv::Mat RenderView(const SceneMesh& scene, const collision::RayCaster& caster,
                   const Eigen::Vector3d& look, const Eigen::Vector3d& right, double pixel) {
  const Eigen::Vector3d up = right.cross(look).normalized();
  const Eigen::AlignedBox3d bounds = scene.mesh.Bounds();
  const Eigen::Vector3d centre = bounds.center();
  const double depth = bounds.sizes().norm();
  double half_w = 0, half_h = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p =
        bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)) - centre;
    half_w = std::max(half_w, std::abs(p.dot(right)));
    half_h = std::max(half_h, std::abs(p.dot(up)));
  }
  const int w = static_cast<int>(std::ceil(2 * half_w / pixel)) + 20;
  const int h = static_cast<int>(std::ceil(2 * half_h / pixel)) + 20;
  const Eigen::Vector3d light = (-look + 0.4 * up - 0.3 * right).normalized();
  const auto cut = [&](int body) {
    const SceneMesh::Body& b = scene.bodies[static_cast<std::size_t>(body)];
    return b.fixed && (b.centre - centre).dot(look) < -0.25 * bounds.sizes().dot(look.cwiseAbs());
  };
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(kBackground[0], kBackground[1], kBackground[2]));
  cv::Mat ids(h, w, CV_32S, cv::Scalar(-1));
  std::vector<collision::RayHit> hits;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d origin = centre + (x + 0.5 - w / 2.0) * pixel * right +
                                     (h / 2.0 - y - 0.5) * pixel * up - depth * look;
      hits.clear();
      caster.CastAll(origin, look, 0, 2 * depth, &hits);
      const auto hit = std::find_if(hits.begin(), hits.end(), [&](const collision::RayHit& r) {
        return !cut(scene.body[static_cast<std::size_t>(r.triangle)]);
      });
      if (hit == hits.end()) continue;
      const int body = scene.body[static_cast<std::size_t>(hit->triangle)];
      const double shade = 0.35 + 0.65 * std::abs(scene.mesh.Normal(hit->triangle).dot(light));
      image.at<cv::Vec3b>(y, x) = scene.bodies[static_cast<std::size_t>(body)].colour * shade;
      ids.at<int>(y, x) = body;
    }
  }
  for (int y = 0; y + 1 < h; ++y) {
    for (int x = 0; x + 1 < w; ++x) {
      const int id = ids.at<int>(y, x);
      if (id != ids.at<int>(y, x + 1) || id != ids.at<int>(y + 1, x)) {
        image.at<cv::Vec3b>(y, x) = cv::Vec3b(60, 60, 60);
      }
    }
  }
  return image;
}

struct SceneOptions {
  RunOptions run;
  std::string png;
};

void RunScene(const SceneOptions& options) {
  const TaskSpec loaded = options.run.LoadTask();
  const std::uint64_t seed = options.run.Seed(loaded);
  std::string title = loaded.name;
  const TaskSpec task = pipeline::SimulatedTask(loaded, seed, 0, DefaultCacheDir());
  if (loaded.bin) title += ", fill " + std::to_string(seed);
  const SceneMesh scene = BuildSceneMesh(task);
  const collision::RayCaster caster(scene.mesh);
  // About 700 pixels across the scene's longer side.
  const double pixel = std::max(1e-4, scene.mesh.Bounds().sizes().maxCoeff() / 700);
  const cv::Mat top =
      RenderView(scene, caster, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), pixel);
  const cv::Mat side =
      RenderView(scene, caster, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), pixel);
  const int header = 40;
  cv::Mat out(header + std::max(top.rows, side.rows), top.cols + side.cols, CV_8UC3,
              cv::Scalar(255, 255, 255));
  top.copyTo(out(cv::Rect(0, header, top.cols, top.rows)));
  side.copyTo(out(cv::Rect(top.cols, header, side.cols, side.rows)));
  cv::putText(out, title + ": from above (left), from the front (right); the target red",
              cv::Point(10, 26), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(40, 40, 40), 1,
              cv::LINE_AA);
  if (!cv::imwrite(options.png, out)) {
    throw InputError("--png (" + options.png + "): the picture could not be written");
  }
  std::printf("-> %s\n", options.png.c_str());
}

}  // namespace

void AddSceneCommand(CLI::App* app) {
  auto options = std::make_shared<SceneOptions>();
  CLI::App* cmd = app->add_subcommand(
      "scene", "Draw a task's scene from above and from the front (a bin filled with the seed)");
  cmd->add_option("task", options->run.task, "task file (YAML)")->required();
  cmd->add_option("--png", options->png, "the picture to write (.png)")->required();
  cmd->add_option("--seed", options->run.seed, "the fill's seed (default: the task's)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options] { RunScene(*options); });
}

}  // namespace ge::app
