#include "ge/pipeline/bin_pick.h"

#include <algorithm>

#include "ge/collision/ray_caster.h"
#include "ge/core/error.h"
#include "ge/sim/bin_fill.h"

namespace ge::pipeline {

std::vector<std::size_t> PickOrder(const TaskSpec& task,
                                   const std::vector<Eigen::Isometry3d>& X_WO) {
  GE_DEMAND(task.bin.has_value());
  const Eigen::Vector3d com = task.object.mass_properties.com;
  const Eigen::Vector3d up = task.bin->X_WB.linear().col(2);
  std::vector<std::size_t> order(X_WO.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Eigen::Vector3d pa = X_WO[a] * com, pb = X_WO[b] * com;
    const bool in_a = task.bin->Inside(pa), in_b = task.bin->Inside(pb);
    if (in_a != in_b) return in_a;
    return up.dot(pa) > up.dot(pb);
  });
  return order;
}

int BinTargets(const TaskSpec& task) {
  GE_DEMAND(task.bin.has_value());
  return task.bin->params.Pick() == BinPickRule::kTop ? 1 : static_cast<int>(task.bin->fill.count);
}

TaskSpec PickFromBin(const TaskSpec& task, std::uint64_t fill_seed, int rank,
                     const std::string& cache_dir, BinPick* pick) {
  GE_DEMAND(task.bin.has_value() && rank >= 0 && rank < BinTargets(task));
  const sim::BinFill fill = sim::FillBin(task, fill_seed, cache_dir);
  BinPick p;
  p.fill_seed = fill_seed;
  p.X_WO = fill.X_WO;
  p.order = PickOrder(task, fill.X_WO);
  p.rank = rank;
  p.target = p.order[static_cast<std::size_t>(rank)];
  for (const Eigen::Isometry3d& X : fill.X_WO) {
    p.inside += task.bin->Inside(X * task.object.mass_properties.com);
  }
  p.deepest_penetration = fill.deepest_penetration;
  p.simulated_time = fill.simulated_time;
  p.from_cache = fill.from_cache;
  p.seconds = fill.seconds;
  if (task.bin->params.Pick() == BinPickRule::kTop && p.inside == 0) {
    throw InputError(task.bin->location + ": bin: no part of fill " + std::to_string(fill_seed) +
                     " came to rest inside the bin, so none is the top one");
  }
  TaskSpec out = task;
  out.X_WO = fill.X_WO[p.target];
  out.neighbours.clear();
  for (std::size_t i = 0; i < fill.X_WO.size(); ++i) {
    if (i != p.target) out.neighbours.push_back({task.object, fill.X_WO[i]});
  }
  if (task.bin->params.Pick() == BinPickRule::kVisible) {
    p.visible_share = VisibleShare(out);
    p.seen = p.visible_share >= task.bin->params.visible_share;
  }
  if (pick) *pick = std::move(p);
  return out;
}

TaskSpec SimulatedTask(const TaskSpec& task, std::uint64_t fill_seed, int rank,
                       const std::string& cache_dir) {
  return task.bin ? PickFromBin(task, fill_seed, rank, cache_dir, nullptr) : task;
}

double VisibleShare(const TaskSpec& task) {
  TriangleMesh others;
  for (const Neighbour& n : task.neighbours) others.Append(n.object.mesh, n.X_WN);
  for (const Box& box : task.environment.boxes) others.Append(MakeBoxMesh(box.size), box.X_WB);
  for (const StaticMesh& m : task.environment.meshes) others.Append(m.mesh, m.X_WM);
  const collision::RayCaster caster(others);
  const Eigen::Vector3d back = -task.approach.direction.normalized();
  TriangleMesh part;
  part.Append(task.object.mesh, task.X_WO);
  double facing = 0, seen = 0;
  std::vector<collision::RayHit> hits;
  for (int t = 0; t < static_cast<int>(part.triangles.size()); ++t) {
    const Eigen::Vector3d n = part.Normal(t);
    if (n.dot(back) <= 0) continue;
    const double area = part.Area(t);
    facing += area;
    const Eigen::Vector3i& f = part.triangles[static_cast<std::size_t>(t)];
    const Eigen::Vector3d a = part.vertices[f[0]], b = part.vertices[f[1]], c = part.vertices[f[2]];
    const Eigen::Vector3d centre = (a + b + c) / 3;
    // The centres of the quarters: the middle one's is the triangle's; the others lie halfway
    // from it to each corner.
    const Eigen::Vector3d quarters[4] = {centre, (centre + a) / 2, (centre + b) / 2,
                                         (centre + c) / 2};
    for (const Eigen::Vector3d& p : quarters) {
      hits.clear();
      caster.CastAll(p + 1e-5 * n, back, 0, 10, &hits);
      if (hits.empty()) seen += area / 4;
    }
  }
  return facing > 0 ? seen / facing : 0;
}

nlohmann::ordered_json BinPickJson(const BinPick& pick) {
  nlohmann::ordered_json parts = nlohmann::ordered_json::array();
  for (const Eigen::Isometry3d& X : pick.X_WO) {
    const Eigen::Vector3d t = X.translation();
    const Eigen::Quaterniond q(X.linear());
    parts.push_back({t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()});
  }
  return {{"fill_seed", pick.fill_seed},
          {"target", pick.target},
          {"rank", pick.rank},
          {"parts_inside", pick.inside},
          {"visible_share", pick.visible_share},
          {"seen", pick.seen},
          {"deepest_penetration_mm", 1e3 * pick.deepest_penetration},
          {"simulated_s", pick.simulated_time},
          {"from_cache", pick.from_cache},
          {"parts", parts}};
}

}  // namespace ge::pipeline
