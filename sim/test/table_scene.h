#pragma once

// The scene most sim tests share: a box standing on a table, gripped across its x faces by
// flat jaws coming straight down.

#include <Eigen/Geometry>

#include "ge/core/geometry.h"
#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"

namespace ge::sim::scenes {

// A 40 x 40 x 60 mm box (1 kg) standing on a table (z = 0), approached from the top.
inline TaskSpec TableTask(double part_friction) {
  TaskSpec task;
  TriangleMesh box = MakeBoxMesh({0.04, 0.04, 0.06});
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.03);
  box.Transform(up);  // base on z = 0 of the part frame
  task.object = MakeObjectModel("box", box, 1.0, part_friction);
  task.environment.planes.push_back({Eigen::Vector3d::UnitZ(), 0.0});
  return task;
}

// Flat jaws 100 mm long, 25 mm wide, 5 mm deep; `force` (N) per jaw.
inline GripperDesign Flat(double friction, double force) {
  GripperDesign g;
  g.name = "flat";
  g.jaw.length = 0.1;
  g.jaw.width = 0.025;
  g.jaw.depth = 0.005;
  g.friction = friction;
  g.max_force = force;
  return g;
}

// Across the x faces, 40 mm wide, TCP 40 mm up the box, approach straight down. The
// fingertips are tcp_offset = 20 mm below the TCP: the jaws cover z in [20, 60] mm.
inline GraspRecord TopGrasp() {
  GraspRecord grasp;
  grasp.id = 7;
  grasp.p_O1 = {0.02, 0, 0.04};
  grasp.p_O2 = {-0.02, 0, 0.04};
  grasp.n_O1 = {1, 0, 0};
  grasp.n_O2 = {-1, 0, 0};
  grasp.width = 0.04;
  grasp.X_OG.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // x = y cross z, y = +x, z = down
  grasp.X_OG.translation() = Eigen::Vector3d(0, 0, 0.04);
  return grasp;
}

}  // namespace ge::sim::scenes
