#pragma once

// The JSON a run records in the store (its settings and summary), which the reports repeat.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ge/core/task_spec.h"
#include "ge/metrics/combined_quality.h"
#include "ge/metrics/wrench_quality.h"
#include "ge/pipeline/evaluation.h"
#include "ge/pipeline/sampling.h"

namespace ge::pipeline {

/// A 64-bit value as 16 hex digits (JSON numbers lose precision past 2^53).
std::string Hex64(std::uint64_t value);

/// The scanned map of a task's environment (null for none): its source, resolution and
/// occupied voxels, and the parts found in its scan (LocatedJson) when the task has any.
nlohmann::ordered_json MapJson(const TaskSpec& task);
/// Each located part's shape, pose (position, quaternion, yaw about z) and fit figures.
nlohmann::ordered_json LocatedJson(const std::vector<LocatedPart>& located);
/// How the grasp databases were built: the sampler's N and what it counts, the target
/// check, the episodes' prefilter and the coverage filter.
nlohmann::ordered_json GraspSettingsJson(const TaskSpec& task);
/// The counts of every grasp database and of the sampler's draws.
nlohmann::ordered_json CountsJson(const GraspDatabases& db);
/// The simulation settings and the models behind the verdicts.
nlohmann::ordered_json SimulationJson(const SimParams& p, const metrics::WrenchParams& w);
/// How the successes are perturbed and the indices combine into Q: {robustness, quality}.
nlohmann::ordered_json ScoringSettingsJson(const TaskSpec& task);
/// Straight / planned / unreachable counts and the planning time.
nlohmann::ordered_json ApproachJson(const ApproachSummary& a);
/// Every index Q may weigh, and Q: {success, coverage, wrench, wrench_top20, robustness,
/// alignment, stress, volume, Q}, null where undefined.
nlohmann::ordered_json IndicesJson(const metrics::QualityIndices& x,
                                   const std::optional<double>& quality);
/// What IndicesJson wrote, read back: the indices and Q.
std::pair<metrics::QualityIndices, std::optional<double>> IndicesFromJson(
    const nlohmann::ordered_json& indices);
/// The indices of an evaluation: its metrics, its perturbed copies' and its jaw's.
metrics::QualityIndices IndicesOf(const Evaluation& e);
/// What a finished evaluation found beyond its stored rows (the store's run summary), Q
/// among them.
nlohmann::ordered_json RunSummaryJson(const Evaluation& e);

/// {stress_mpa, stress_at_mm (z in the jaw's frame), stress_index, volume_cm3, volume_index}.
nlohmann::ordered_json JawJson(const metrics::JawIndices& jaw);

}  // namespace ge::pipeline
