// `gripper-eval jaw G.yaml --stl OUT.stl`: a gripper's jaw as a mesh to print, with its
// stress and volume indices.

#include <cstdio>
#include <memory>
#include <string>

#include "chart.h"
#include "commands.h"
#include "ge/core/error.h"
#include "ge/core/gripper.h"
#include "ge/core/gripper_file.h"
#include "ge/core/mesh_io.h"
#include "ge/metrics/jaw_indices.h"
#include "jaw_picture.h"
#include "output.h"

namespace ge::app {
namespace {

struct JawOptions {
  std::string gripper;
  std::string stl;
  std::string png;
};

void RunJaw(const JawOptions& options) {
  if (options.stl.empty() && options.png.empty()) {
    throw InputError("jaw: give --stl OUT.stl, --png OUT.png or both");
  }
  const GripperDesign g = LoadGripperFile(options.gripper);
  const TriangleMesh jaw = JawMesh(g);
  if (!options.stl.empty()) WriteFileAtomically(options.stl, BinaryStl(jaw, 1000));
  if (!options.png.empty()) chart::SavePng(JawPicture(jaw, "jaw of " + g.name), options.png);
  const Eigen::Vector3d size = 1000 * jaw.Bounds().sizes();
  const std::string& out = options.stl.empty() ? options.png : options.stl;
  std::printf("-> %s: one jaw of %s, %zu triangles, %.1f x %.1f x %.1f mm, %.2f cm^3\n",
              out.c_str(), g.name.c_str(), jaw.triangles.size(), size.x(), size.y(), size.z(),
              1e6 * jaw.SignedVolume());
  const metrics::JawIndices indices = metrics::JawIndicesOf(g);
  std::printf(
      "stress at %g N on the TCP: %.2f MPa, %.1f mm behind the tip; index %.3f (limit %g MPa)\n",
      g.max_force, indices.stress.max / 1e6, -1e3 * indices.stress.at, indices.stress_index,
      g.stress_limit / 1e6);
  std::printf("volume of the pair: %.2f cm^3; index %.3f (limit %g cm^3)\n", 1e6 * indices.volume,
              indices.volume_index, 1e6 * g.volume_limit);
}

}  // namespace

void AddJawCommand(CLI::App* app) {
  auto options = std::make_shared<JawOptions>();
  CLI::App* cmd = app->add_subcommand(
      "jaw", "Write a gripper's jaw as a binary STL in mm, ready to print, or as a picture");
  cmd->add_option("gripper", options->gripper, "gripper file (YAML)")->required();
  cmd->add_option("--stl", options->stl, "the mesh to write (.stl)");
  cmd->add_option("--png", options->png, "four views of it (.png)");
  cmd->callback([options] { RunJaw(*options); });
}

}  // namespace ge::app
