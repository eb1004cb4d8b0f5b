// Scores a reference jaw on the table scene through the installed libraries: the whole
// pipeline (sampling, planning, Bullet, the metrics) as another project links it.
#include <cstdio>
#include <string>

#include "ge/core/gripper_file.h"
#include "ge/core/task_spec.h"
#include "ge/pipeline/evaluation.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer PROJECT_DIR\n");
    return 2;
  }
  const std::string data = std::string(argv[1]) + "/data/";
  ge::TaskSpec task = ge::LoadTaskFile(data + "tasks/table_cylinders.yaml");
  task.sampling.n = 60;   // a few dozen episodes
  task.robustness.n = 0;  // no perturbed copies
  const ge::GripperDesign gripper = ge::LoadGripperFile(data + "grippers/c_flat.yaml");
  ge::pipeline::EvaluationOptions options;
  options.seed = 1;
  const ge::pipeline::Evaluation e = ge::pipeline::Evaluate(task, gripper, options, nullptr, 0);

  const ge::metrics::MetricCounts& c = e.metrics.counts;
  std::printf("%s, %s: S = %.3f, %lld episodes, %lld successes\n", task.name.c_str(),
              gripper.name.c_str(), e.metrics.success_ratio.value_or(-1),
              static_cast<long long>(e.episodes.size()), static_cast<long long>(c.num_success));
  // Jaw c grips most of the middle cylinder's targets from the top (README: S = 0.83).
  const bool ok = c.num_filtered_targets > 0 &&
                  static_cast<std::int64_t>(e.episodes.size()) == c.num_filtered_targets &&
                  c.num_success > 0 && e.metrics.success_ratio && *e.metrics.success_ratio > 0.5;
  return ok ? 0 : 1;
}
