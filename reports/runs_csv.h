#pragma once

// A sweep's records as one flat CSV table (`warmstart report --format csv`).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace warmstart::reports {

// The records of a sweep as one flat CSV table (RFC 4180, a header line, "\n" line ends):
//   * flight records (warmstart.flight/1): one row per flight;
//   * solves records (warmstart.solves/1): one row per solved problem, the run's fields and then
//     the problem's, prefixed "problem.".
// Columns are every scalar field, nested objects flattened with "." (config.map.pixel_stride,
// timing_breakdown_ms.rendering); a numeric array of at most 4 entries becomes one column per
// entry (final_position.0 .. .2); longer arrays and arrays of objects (replan_log, path, ...)
// are left out. Columns: the run's identity and outcome first (sweep, scene, planner,
// world_seed, run_seed, run_index, success, those present), then the rest in the order first
// seen (a record's keys sorted); a field a row lacks is an empty cell.
// Numbers as JSON writes them (round-trip exact), booleans true / false, null empty.
std::string RunsCsv(const std::vector<nlohmann::json>& runs);

}  // namespace warmstart::reports
