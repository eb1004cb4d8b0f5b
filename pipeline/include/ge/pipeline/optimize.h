#pragma once

// The search over a gripper's parameters (`gripper-eval optimize`): NLopt over the design
// space's box, every candidate evaluated on the same seeds (common random numbers, so that
// sampling noise does not steer the search), every evaluation a run in the store, so that
// an interrupted search replays what it has and goes on from there.

#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ge/core/design_space.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/metrics/combined_quality.h"

namespace ge::store {
class Store;
}

namespace ge::pipeline {

/// One design the search tried.
struct Candidate {
  int index{0};           // in evaluation order, from 0
  std::vector<double> x;  // the space's parameters (SI)
  GripperDesign design;
  std::string problem;                // why the design cannot be built; "" when it can
  std::vector<std::string> violated;  // the constraints it misses: "stress 0.31 < 0.5"
  metrics::QualityIndices indices;    // each the mean over the seeds where it is defined
  std::optional<double> quality;      // the mean Q over the seeds, an undefined Q as 0
  double objective{0};                // what the search maximises: Q, or < 0 when infeasible
  int resumed{0};                     // of its evaluations, those the store held complete

  bool Feasible() const { return problem.empty() && violated.empty(); }
};

/// A gripper of the space's compare list, on the same seeds once the search has ended.
struct Compared {
  std::string name;
  metrics::QualityIndices indices;  // as a candidate's: means over the seeds
  std::optional<double> quality;
  int resumed{0};
};

struct OptimizeOptions {
  int threads{1};
  std::string cache_dir;                   // convex decompositions; "" for none
  std::uint64_t seed{0};                   // the global algorithms' own random draws
  const std::atomic<bool>* stop{nullptr};  // once true, the search ends after the evaluation
  std::function<void(const Candidate&)> on_candidate;  // after each one, e.g. to print it
};

struct OptimizeResult {
  std::vector<Candidate> candidates;
  std::optional<int> best;         // the feasible candidate with the highest objective
  std::vector<Compared> compared;  // the space's compare grippers, in its order
  bool complete{false};            // false when stopped: a rerun goes on from the store
  std::string ended;               // why the search ended
};

/// The store's meta keys of a search: what it is (the task, start, space and seed; a rerun
/// must match), each candidate as CandidateJson, each compared gripper ({name, indices})
/// and how it ended.
inline constexpr std::string_view kSearchKey{"optimize"};
inline constexpr std::string_view kSearchResultKey{"optimize/result"};
std::string CandidateKey(int index);
std::string CompareKey(int index);

/// {index, name, x, feasible, problem, violated, indices (IndicesJson, with Q), objective,
/// resumed}.
nlohmann::ordered_json CandidateJson(const Candidate& c);

/// Searches `space` from `start` on `task` (with the space's N and seeds applied). Each
/// evaluation is a run of `store` (kind "study", its settings naming the candidate and its
/// parameters); a stored complete run is taken as it is, a stored interrupted one resumed.
/// Invalid designs are scored, not simulated. Each candidate is recorded in the store's
/// meta as it ends, so that `report` needs the store alone. A store that holds a study or
/// another search throws InputError.
OptimizeResult Optimize(const TaskSpec& task, const GripperDesign& start, const DesignSpace& space,
                        const OptimizeOptions& options, store::Store* store);

}  // namespace ge::pipeline
