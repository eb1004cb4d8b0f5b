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
/// approached from the top within 45 degrees. `num_samples` sets sampling.n.
TaskSpec ExampleTableTask(std::int64_t num_samples);

}  // namespace ge
