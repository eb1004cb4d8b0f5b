#pragma once

// A stored run's inputs loaded again, for what needs the scene: the viewer and `replay`.

#include <string>

#include "ge/store/store.h"
#include "html_report.h"

namespace ge::app {

/// The task and gripper `record` was evaluated with, loaded from the files its settings name
/// (paths as given when it ran: load from the same folder), its map resolved, and for a bin
/// its fill picked: the scene the run simulated. Throws InputError naming the run and why
/// when it cannot be: a built-in example, a file that is gone, or one that has changed since
/// (its digest in the study's identity).
ViewedRun LoadStoredRun(const store::Store& db, const store::RunRecord& record);

}  // namespace ge::app
