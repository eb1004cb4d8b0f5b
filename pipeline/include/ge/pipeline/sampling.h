#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ge/core/grasp.h"
#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"
#include "ge/grasp/sampler.h"

namespace ge::store {
class Store;
}

namespace ge::pipeline {

/// The grasp databases of one gripper on one task, up to (not including) simulation.
struct GraspDatabases {
  std::vector<GraspRecord> samples;
  std::vector<GraspRecord> targets;
  std::vector<GraspRecord> filtered_samples;  // by the coverage filter: C's denominator
  std::vector<GraspRecord> filtered_targets;  // by the prefilter: the episodes' targets
  grasp::SamplerCounts sampler;
  bool sampler_exhausted{false};
  std::map<std::string, double> seconds;  // wall time per stage
};

/// Samples and targets -> SE(3) filters (SPEC §2.1-2.3), each stage written to `store` (when
/// not null) under `run` in one transaction as soon as it is done. Stages the run already
/// has (a resumed run) are not written again; a stored stage whose size differs from the
/// one built now throws InputError naming the store (it was written with other settings).
GraspDatabases BuildGraspDatabases(const TaskSpec& task, const GripperDesign& gripper,
                                   std::uint64_t seed, int threads, store::Store* store,
                                   std::int64_t run);

/// A 64-bit FNV-1a digest of a database's records (ids, contacts, widths, poses as raw
/// doubles): equal digests mean equal databases, bit for bit.
std::uint64_t Digest(const std::vector<GraspRecord>& grasps);

}  // namespace ge::pipeline
