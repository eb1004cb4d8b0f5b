#pragma once

#include <vector>

#include "ge/core/gripper.h"
#include "ge/core/task_spec.h"

namespace ge {

/// The seven hand-designed jaws of the method's original experiments (SPEC §4), all 50 N,
/// 100 mm opening, plastic: a standard, b chamfered, c flat, d square, e cutout,
/// f chamfered with cutout, g clumsy. data/grippers/ holds the same designs as files.
std::vector<GripperDesign> ReferenceGrippers();

/// Table picking (SPEC §4, scene C), built in code: nine cylinders (r 20 mm, h 100 mm, 1 kg)
/// standing on a table on a 3 x 3 grid of 75 mm cells, the middle one the target,
/// approached from the top within 45 degrees. `n` sets sampling.n.
TaskSpec ExampleTableTask(std::int64_t n);

/// A scanned cell, built in code: the stereo scan of a table with a mug at `cloud` (cropped
/// to 1.5 m, levelled, a 5 mm map) and a generated cylinder (r 20 mm, h 100 mm, 1 kg)
/// standing on the table 13 cm from the mug, approached from the top within 45 degrees.
/// The map is captured when scene::ResolveMap is called. `n` sets sampling.n.
TaskSpec ExampleScanTask(std::int64_t n, const std::string& cloud);

}  // namespace ge
