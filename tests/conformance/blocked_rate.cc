// The engines' disagreement rate on the reference scenes' targets (issue 18): of the filtered
// targets that the planner passes as free, how many episodes stop at once, blocked or on a
// fixed obstacle, and how many start, or reach their grasp pose, in penetration in Bullet.
// The store keeps each episode's outcome and reason but not the step it ended at, so this
// samples, plans and simulates the targets again, as `gripper-eval evaluate` does.
//
//   ge_conformance_rate [STUDY [SEEDS]]   from the project's root; default
//   data/studies/reference_quick.yaml (N = 200) and its first seed

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engines.h"
#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/study_spec.h"
#include "ge/pipeline/sampling.h"
#include "ge/scene_capture/scene_capture.h"

namespace ge::conformance {
namespace {

// What the free targets of one scene, or of one gripper on it, did.
struct Counts {
  int targets{0};      // filtered
  int free{0};         // given an approach by the planner
  int blocked{0};      // episodes that ended blocked...
  int blocked_now{0};  // ...within the steps a penetration from the first one takes to show
  int fixed{0};        // episodes that ended on a fixed obstacle...
  int fixed_now{0};    // ...at the first step
  int start_in{0};     // Bullet penetrates at the approach's first pose
  int grasp_in{0};     // ... at the grasp pose
  int grasp_deep{0};   // ... deeper than the margin there
  double deepest{0};   // m, at the grasp pose

  void Add(const Counts& c) {
    targets += c.targets;
    free += c.free;
    blocked += c.blocked;
    blocked_now += c.blocked_now;
    fixed += c.fixed;
    fixed_now += c.fixed_now;
    start_in += c.start_in;
    grasp_in += c.grasp_in;
    grasp_deep += c.grasp_deep;
    deepest = std::max(deepest, c.deepest);
  }
};

void Print(const std::string& scene, const std::string& gripper, const Counts& c) {
  std::printf("%-16s %-19s %7d %5d %7d %4d %5d %4d %6d %6d %5d %8.2f\n", scene.c_str(),
              gripper.c_str(), c.targets, c.free, c.blocked, c.blocked_now, c.fixed, c.fixed_now,
              c.start_in, c.grasp_in, c.grasp_deep, c.deepest * 1e3);
}

Counts Run(const TaskSpec& task, const GripperDesign& gripper, std::uint64_t seed) {
  const Engines engines(task, gripper, DefaultCacheDir());
  const pipeline::GraspDatabases databases =
      pipeline::BuildGraspDatabases(task, gripper, seed, 1, nullptr, 0);
  sim::SimWorkspace workspace(engines.model());
  const SimParams& p = task.simulation;
  Counts c;
  c.targets = static_cast<int>(databases.filtered_targets.size());
  for (const GraspRecord& target : databases.filtered_targets) {
    const planning::PlanResult plan = engines.planner().Plan(target, seed);
    if (plan.status != planning::PlanStatus::kStraight &&
        plan.status != planning::PlanStatus::kPlanned) {
      continue;
    }
    ++c.free;
    c.start_in += engines.BulletDepth(target, plan.path.front()) > 0;
    const double depth = engines.BulletDepth(target, plan.path.back());
    c.grasp_in += depth > 0;
    c.grasp_deep += depth > p.collision_margin;
    c.deepest = std::max(c.deepest, depth);
    const sim::EpisodeOutcome out = workspace.Run(target, plan.path);
    if (out.record.reason == FailureReason::kBlocked) {
      ++c.blocked;
      c.blocked_now += out.steps <= p.Steps(p.penetration_time);
      std::printf("  blocked, %s target %lld after %d steps: %s\n", gripper.name.c_str(),
                  static_cast<long long>(target.id), out.steps, out.note.c_str());
    }
    if (out.record.reason == FailureReason::kFixedCollision) {
      ++c.fixed;
      c.fixed_now += out.steps == 1;
    }
  }
  return c;
}

int Main(int argc, char** argv) {
  const StudySpec study = LoadStudyFile(argc > 1 ? argv[1] : "data/studies/reference_quick.yaml");
  const int seeds =
      std::min<int>(argc > 2 ? std::atoi(argv[2]) : 1, static_cast<int>(study.seeds.size()));
  std::printf("%s, N = %lld, seeds:", study.name.c_str(),
              static_cast<long long>(study.tasks.front().sampling.n));
  for (int s = 0; s < seeds; ++s) {
    std::printf(" %llu", static_cast<unsigned long long>(study.seeds[s]));
  }
  std::printf(
      "\nfree: the planner gave an approach; blocked, fixed (on a fixed obstacle): how the "
      "episode ended, and how many of them at once (now: within %d steps, at step 1); start, "
      "grasp: Bullet penetrates at the approach's first pose, at the grasp pose (deep: more "
      "than the margin; deepest, mm)\n",
      SimParams{}.Steps(SimParams{}.penetration_time));
  std::printf("%-16s %-19s %7s %5s %7s %4s %5s %4s %6s %6s %5s %8s\n", "scene", "gripper",
              "targets", "free", "blocked", "now", "fixed", "now", "start", "grasp", "deep",
              "deepest");
  for (TaskSpec task : study.tasks) {
    scene::ResolveMap(&task, DefaultCacheDir());
    Counts scene;
    for (const GripperDesign& gripper : study.grippers) {
      for (int s = 0; s < seeds; ++s) {
        const Counts c = Run(task, gripper, study.seeds[s]);
        Print(task.name, gripper.name, c);
        scene.Add(c);
      }
    }
    Print(task.name, "all", scene);
    std::printf(
        "%s: %d of %d free targets (%.2f %%) stopped at once (blocked or on a fixed "
        "obstacle); %d (%.2f %%) start in penetration in Bullet, %d (%.2f %%) are in "
        "penetration at the grasp pose\n\n",
        task.name.c_str(), scene.blocked_now + scene.fixed_now, scene.free,
        100.0 * (scene.blocked_now + scene.fixed_now) / std::max(1, scene.free), scene.start_in,
        100.0 * scene.start_in / std::max(1, scene.free), scene.grasp_in,
        100.0 * scene.grasp_in / std::max(1, scene.free));
  }
  return 0;
}

}  // namespace
}  // namespace ge::conformance

int main(int argc, char** argv) {
  try {
    return ge::conformance::Main(argc, argv);
  } catch (const ge::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
