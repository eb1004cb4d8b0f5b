// The Python module gripper_eval: one evaluation, its task and gripper files loaded as
// `gripper-eval evaluate` loads them, its results as Python objects.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "ge/core/content_cache.h"
#include "ge/core/error.h"
#include "ge/core/gripper_file.h"
#include "ge/core/parallel.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/run_json.h"
#include "ge/scene_capture/scene_capture.h"

namespace py = pybind11;

namespace ge::python {
namespace {

py::object OrNone(const std::optional<double>& x) {
  return x ? py::object(py::float_(*x)) : py::object(py::none());
}

// A NumPy array of `dtype` when NumPy can be imported, else the list itself: the same
// indexing and iteration either way.
py::object Column(const py::list& values, const py::object& numpy, const char* dtype) {
  if (numpy.is_none()) return values;
  return numpy.attr("array")(values, py::arg("dtype") = dtype);
}

py::object ImportNumpy() {
  try {
    return py::module_::import("numpy");
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    return py::none();
  }
}

// One column per field of the episodes, in target order.
py::dict EpisodeColumns(const std::vector<EpisodeRecord>& episodes) {
  py::list id, outcome, reason, epsilon, interference, slip;
  for (const EpisodeRecord& e : episodes) {
    id.append(e.grasp_id);
    outcome.append(std::string(ToString(e.outcome)));
    reason.append(std::string(ToString(e.reason)));
    epsilon.append(e.epsilon);
    interference.append(e.interference);
    slip.append(e.slip);
  }
  const py::object numpy = ImportNumpy();
  py::dict columns;
  columns["grasp_id"] = Column(id, numpy, "int64");
  columns["outcome"] = Column(outcome, numpy, "str");
  columns["reason"] = Column(reason, numpy, "str");
  columns["epsilon"] = Column(epsilon, numpy, "float64");
  columns["interference"] = Column(interference, numpy, "float64");
  columns["slip"] = Column(slip, numpy, "float64");
  return columns;
}

py::dict Counts(const metrics::MetricCounts& c, std::size_t episodes) {
  py::dict counts;
  counts["filtered_samples"] = c.num_filtered_samples;
  counts["filtered_targets"] = c.num_filtered_targets;
  counts["episodes"] = episodes;
  counts["success"] = c.num_success;
  counts["interference"] = c.num_interference;
  counts["covered"] = c.num_covered;
  counts["failure"] = c.num_failure;
  counts["unstable"] = c.num_unstable;
  py::dict by_reason;
  for (const auto& [reason, n] : c.by_reason) by_reason[py::str(std::string(ToString(reason)))] = n;
  counts["by_reason"] = by_reason;
  return counts;
}

py::dict Evaluate(const std::string& task_file, const std::string& gripper_file,
                  std::optional<std::int64_t> samples, std::optional<std::uint64_t> seed,
                  int threads, const std::optional<std::string>& approach,
                  std::optional<int> robustness) {
  if (threads < 0) throw py::value_error("threads must be >= 0 (0: every core)");
  if (approach && *approach != "planned" && *approach != "straight") {
    throw py::value_error("approach must be 'planned' or 'straight'");
  }
  TaskSpec task;
  pipeline::EvaluationOptions options;
  pipeline::Evaluation e;
  std::string gripper_name;
  {
    // Loading (a scan may be captured) and evaluating touch no Python object.
    py::gil_scoped_release release;
    task = scene::LoadSingleTask(task_file, DefaultCacheDir());
    // Checked as the task file's sampling.n and robustness.n are.
    if (samples) task.sampling.n = *samples;
    task.sampling.ValidateOrThrow();
    if (robustness) task.robustness.n = *robustness;
    task.robustness.ValidateOrThrow();
    if (approach) task.planning.enabled = *approach == "planned";
    const GripperDesign gripper = LoadGripperFile(gripper_file);
    gripper_name = gripper.name;
    options.seed = seed ? *seed : task.seed;
    options.threads = threads > 0 ? threads : HardwareThreads();
    options.cache_dir = DefaultCacheDir();
    e = pipeline::Evaluate(task, gripper, options, nullptr, 0);
  }
  const metrics::GripperMetrics& m = e.metrics;
  py::dict r;
  r["task"] = task.name;
  r["gripper"] = gripper_name;
  r["seed"] = options.seed;
  r["samples"] = task.sampling.n;
  r["complete"] = e.complete;
  r["S"] = OrNone(m.success_ratio);
  r["C"] = OrNone(m.coverage);
  r["W"] = OrNone(m.wrench);
  r["W20"] = OrNone(m.wrench_top20);
  r["robustness"] = OrNone(e.robustness.robustness);
  r["alignment"] = OrNone(e.robustness.alignment);
  r["Q"] = OrNone(e.quality);
  r["stress_index"] = e.jaw.stress_index;
  r["volume_index"] = e.jaw.volume_index;
  r["counts"] = Counts(m.counts, e.episodes.size());
  // What the store keeps of the run (the databases' counts, the approach, the jaw, the
  // perturbed copies, the timings), as report.json has it.
  r["summary"] = py::module_::import("json").attr("loads")(pipeline::RunSummaryJson(e).dump());
  r["episodes"] = EpisodeColumns(e.episodes);
  return r;
}

}  // namespace
}  // namespace ge::python

PYBIND11_MODULE(gripper_eval, m) {
  m.doc() = "Scores parallel-jaw gripper finger designs (gripper-eval's pipeline).";
  // The command line prints these as "error: <what>" and exits 2.
  // pybind11's translator type takes the pointer by value.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ge::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("evaluate", &ge::python::Evaluate, py::arg("task"), py::arg("gripper"),
        py::arg("samples") = py::none(), py::arg("seed") = py::none(), py::arg("threads") = 0,
        py::arg("approach") = py::none(), py::arg("robustness") = py::none(),
        R"(Samples, plans, simulates and scores `gripper` (a gripper file) on `task` (a task
file, scanned cells included), as `gripper-eval evaluate --task --gripper` does.

samples: N (default the task's sampling.n); seed: default the task's; threads: workers
(0: every core); approach: "planned" or "straight" (default the task's planning.enabled);
robustness: the successes' perturbed copies (default the task's robustness.n; 0: no R, A).
Returns a dict: task, gripper, seed, samples, complete; S, C, W, W20, robustness,
alignment, Q (None where undefined), stress_index, volume_index; counts; summary (the
run summary of report.json); episodes: one column per field (grasp_id, outcome, reason,
epsilon, interference, slip), NumPy arrays when NumPy is installed, else lists.
Raises ValueError with the file:line:column message of a bad input file.)");
}
