#include "ge/pipeline/sampling.h"

#include <cstring>
#include <stdexcept>

#include "ge/collision/gripper_geometry.h"
#include "ge/core/error.h"
#include "ge/core/hash.h"
#include "ge/grasp/se3_filter.h"
#include "ge/grasp/target_check.h"
#include "ge/store/store.h"
#include "stopwatch.h"

namespace ge::pipeline {
using internal::Stopwatch;

GraspDatabases BuildGraspDatabases(const TaskSpec& task, const GripperDesign& gripper,
                                   std::uint64_t seed, int threads, store::Store* store,
                                   std::int64_t run) {
  GraspDatabases db;
  // A resumed run keeps the stages it has; the databases are rebuilt (they are
  // deterministic, and cheap next to the episodes) rather than read back, so that the
  // episodes see exactly the grasps an uninterrupted run would.
  const std::vector<store::StageInfo> written =
      store ? store->Stages(run) : std::vector<store::StageInfo>();
  auto record = [&](const char* stage, const std::vector<GraspRecord>& grasps, double seconds) {
    db.seconds[stage] = seconds;
    if (!store) return;
    const store::StageInfo* it = store::FindStage(written, stage);
    if (!it) {
      store->WriteGraspStage(run, stage, grasps, db.seconds[stage]);
    } else if (it->count != static_cast<std::int64_t>(grasps.size())) {
      ThrowInputError({store->path()},
                      "run " + std::to_string(run) + " of the store holds " +
                          std::to_string(it->count) + " " + stage + ", but " +
                          std::to_string(grasps.size()) +
                          " were sampled now: the store was written with other settings or "
                          "by another build");
    }
  };
  {
    const Stopwatch clock;
    const collision::GripperGeometry geometry(gripper);
    const grasp::TargetChecker checker(task, geometry);
    grasp::SampleSet set = grasp::SampleGrasps(task.object, task.X_WO, task.approach, task.sampling,
                                               gripper.max_opening, seed, threads, &checker);
    db.samples = std::move(set.grasps);
    db.targets = std::move(set.targets);
    db.sampler = set.counts;
    db.sampler_exhausted = set.exhausted;
    record("samples", db.samples, clock.Seconds());
    // The targets are checked as they are drawn: their time is in the samples stage.
    record("targets", db.targets, 0);
  }
  {
    const Stopwatch clock;
    db.filtered_samples = grasp::FilterSe3(db.samples, task.coverage_filter);
    record("filtered_samples", db.filtered_samples, clock.Seconds());
  }
  {
    const Stopwatch clock;
    db.filtered_targets = grasp::FilterSe3(db.targets, task.filter);
    record("filtered_targets", db.filtered_targets, clock.Seconds());
  }
  return db;
}

std::uint64_t Digest(const std::vector<GraspRecord>& grasps) {
  Fnv1a h;
  for (const GraspRecord& g : grasps) {
    h.AddValue(g.id);
    for (const Eigen::Vector3d* v : {&g.p_O1, &g.n_O1, &g.p_O2, &g.n_O2}) {
      h.Add(v->data(), 3 * sizeof(double));
    }
    h.AddValue(g.width);
    h.Add(g.X_OG.matrix().data(), 16 * sizeof(double));
  }
  return h.value();
}

}  // namespace ge::pipeline
