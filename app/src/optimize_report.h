#pragma once

// The reports of a design search, from its store alone: `optimize` writes them at the end,
// `report DIR` again.

#include <filesystem>

#include "ge/store/store.h"

namespace ge::app {

/// True when the store holds a search (pipeline::kSearchKey), not a study.
bool HoldsSearch(const store::Store& db);

/// Writes DIR/optimize.csv (one row per candidate: its parameters, indices, Q, objective and
/// the best so far), DIR/report.json (the search, how it ended, the best candidate and every
/// candidate, and the compared grippers) and DIR/plots/convergence.png (Q per evaluation
/// and the best so far); with compared grippers, DIR/compare.csv and DIR/plots/compare.png
/// (their indices and Q beside the best design's); and DIR/report.html, the summary of the
/// best design and the compared grippers.
void WriteSearchReports(const store::Store& db, const std::filesystem::path& dir);

}  // namespace ge::app
