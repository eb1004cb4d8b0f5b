// Throughput of the sampling stages on the rotor cap belt scene (N = 10 000 samples): each
// stage alone, and the whole `sample` pipeline (N = 10 000 targets) without the store.
//   build/bench/ge_bench_sample [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include "ge/collision/gripper_geometry.h"
#include "ge/core/gripper_file.h"
#include "ge/core/task_spec.h"
#include "ge/grasp/sampler.h"
#include "ge/grasp/se3_filter.h"
#include "ge/grasp/target_check.h"
#include "ge/pipeline/sampling.h"

namespace ge {
namespace {

const TaskSpec& Task() {
  static const TaskSpec task = LoadTaskFile(GE_SOURCE_DIR "/data/tasks/belt_rotorcap.yaml");
  return task;
}

const GripperDesign& Gripper() {
  static const GripperDesign g = LoadGripperFile(GE_SOURCE_DIR "/data/grippers/a_standard.yaml");
  return g;
}

int Threads(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

// The task's sampling as N = 10 000 samples, so that the stages see the same draws.
SamplerParams Samples() {
  SamplerParams p = Task().sampling;
  p.count = "samples";
  return p;
}

void BM_Sampler(benchmark::State& state) {
  const TaskSpec& t = Task();
  for (auto _ : state) {
    const grasp::SampleSet set = grasp::SampleGrasps(t.object, t.X_WO, t.approach, Samples(),
                                                     Gripper().max_opening, 1, Threads(state));
    benchmark::DoNotOptimize(set.grasps.data());
  }
  state.SetItemsProcessed(state.iterations() * Samples().n);
}

// The sampler with the target check of every sample: less BM_Sampler, the check's cost.
void BM_SamplerWithTargetCheck(benchmark::State& state) {
  const TaskSpec& t = Task();
  const collision::GripperGeometry geometry(Gripper());
  const grasp::TargetChecker checker(t, geometry);
  for (auto _ : state) {
    const grasp::SampleSet set =
        grasp::SampleGrasps(t.object, t.X_WO, t.approach, Samples(), Gripper().max_opening, 1,
                            Threads(state), &checker);
    benchmark::DoNotOptimize(set.targets.data());
  }
  state.SetItemsProcessed(state.iterations() * Samples().n);
}

void BM_Filter(benchmark::State& state) {
  const TaskSpec& t = Task();
  const grasp::SampleSet set =
      grasp::SampleGrasps(t.object, t.X_WO, t.approach, Samples(), Gripper().max_opening, 1, 2);
  for (auto _ : state) benchmark::DoNotOptimize(grasp::FilterSe3(set.grasps, t.filter).size());
  state.SetItemsProcessed(state.iterations() * set.grasps.size());
}

void BM_WholeSample(benchmark::State& state) {
  for (auto _ : state) {
    const pipeline::GraspDatabases db =
        pipeline::BuildGraspDatabases(Task(), Gripper(), 1, Threads(state), nullptr, 0);
    benchmark::DoNotOptimize(db.filtered_targets.size());
  }
  state.SetItemsProcessed(state.iterations() * Task().sampling.n);
}

BENCHMARK(BM_Sampler)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SamplerWithTargetCheck)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Filter)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholeSample)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ge

BENCHMARK_MAIN();
