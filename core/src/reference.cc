#include "ge/core/reference.h"

#include <cmath>

namespace ge {
namespace {

GripperDesign Reference(const char* name, double width, double depth) {
  GripperDesign g;
  g.name = name;
  g.jaw.length = 0.1;
  g.jaw.width = width;
  g.jaw.depth = depth;
  g.tcp_offset = 0.02;
  g.max_opening = 0.1;
  g.max_force = 50;
  g.max_speed = 0.1;
  g.friction = 0.4;
  return g;
}

void Chamfer(GripperDesign* g) {
  g->jaw.chamfer_depth = 0.025;
  g->jaw.chamfer_angle = M_PI / 4;
}

void Cutout(GripperDesign* g) {
  g->jaw.cutout = {CutoutType::kPrismatic, 0.01, 2 * M_PI / 3, 0, 0.02};
}

// A cylinder standing on the table z = 0, approached from the top within 45 degrees.
TaskSpec TopPick(const std::string& name, std::int64_t n) {
  TaskSpec task;
  task.name = name;
  task.source = "built-in";
  task.object = MakeObjectModel("cylinder", MakeCylinderMesh(0.02, 0.1, 32), 1.0, 0.4);
  task.environment.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  task.approach.direction = -Eigen::Vector3d::UnitZ();
  task.approach.cone_angle = M_PI / 4;
  task.sampling.n = n;
  task.seed = 1;
  return task;
}

}  // namespace

std::vector<GripperDesign> ReferenceGrippers() {
  std::vector<GripperDesign> out = {
      Reference("a_standard", 0.02, 0.025), Reference("b_chamfered", 0.02, 0.025),
      Reference("c_flat", 0.025, 0.005),    Reference("d_square", 0.01, 0.01),
      Reference("e_cutout", 0.02, 0.025),   Reference("f_chamfered_cutout", 0.02, 0.025),
      Reference("g_clumsy", 0.02, 0.05)};
  Chamfer(&out[1]);
  Cutout(&out[4]);
  Chamfer(&out[5]);
  Cutout(&out[5]);
  return out;
}

TaskSpec ExampleScanTask(std::int64_t n, const std::string& cloud) {
  TaskSpec task = TopPick("scan_table_cylinder", n);
  task.X_WO.translation() = Eigen::Vector3d(-0.14, -0.11, 0);
  CaptureSettings capture;
  capture.cloud = cloud;
  // The camera looks along -z of the scan frame: the table and the mug lie within 1.5 m.
  capture.crop = Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, -1.5), Eigen::Vector3d(3, 3, 0));
  task.environment.capture = capture;
  return task;
}

TaskSpec ExampleTableTask(std::int64_t n) {
  constexpr double kCell = 0.075;
  TaskSpec task = TopPick("table_cylinders", n);
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      if (i == 0 && j == 0) continue;
      Neighbour neighbour;
      neighbour.object = task.object;
      neighbour.X_WN.translation() = Eigen::Vector3d(i * kCell, j * kCell, 0);
      task.neighbours.push_back(neighbour);
    }
  }
  return task;
}

}  // namespace ge
