#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace warmstart::reports {

// Reads DIR/runs.jsonl of every directory (shards of one sweep, or several sweeps) into one
// list. Every line must be a JSON object of one schema (warmstart.flight/1 or
// warmstart.solves/1) with a "key"; a malformed line, a mixed schema or a key seen twice is an
// InputError naming file and line. Records are read strictly: every key a report reads must be
// there with the right type (a number, or null for a value that was not finite), else an
// InputError names the file, the line and the key. A record of a run that threw
// (failure_reason "error") needs only its identity and the error. A torn last line (an
// interrupted writer) is skipped.
std::vector<nlohmann::json> LoadRuns(const std::vector<std::string>& directories);

// A numeric field, NaN when absent or not a number.
double NumberOrNaN(const nlohmann::json& record, const char* key);

}  // namespace warmstart::reports
