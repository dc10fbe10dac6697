#pragma once

// Running a sweep: the runs of one shard not yet recorded, `jobs` at a time on a pool of worker
// threads (each run in a child process of its own with --isolate, see isolated_run.h), every
// record appended to the durable out_dir/runs.jsonl (runs_log.h), with a progress display.

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/sweep/isolated_run.h"
#include "benchmarks/sweep/runs_log.h"
#include "benchmarks/sweep/sweep_config.h"

namespace warmstart::sweep {

struct SweepOptions {
  std::string out_dir;
  int jobs = 1;             // flights in parallel (threads)
  bool resume = false;      // skip runs already in out_dir/runs.jsonl
  int shard_index = 1;      // run the shard_index-th (1-based) of shard_count disjoint parts
  int shard_count = 1;
  bool force_plain_progress = false;  // plain progress lines even on a terminal
  // Each run in a child process of its own: a run that crashes the process (a signal, an
  // abort) is recorded as failure_reason "crashed" with the signal, one still running after
  // run_timeout_s (wall seconds, > 0) is killed and recorded as "timeout"; the sweep goes on.
  // The child is a fresh process (posix_spawn of this executable with child_command as its
  // argv, so nothing of this process's threads or locks is inherited) that re-runs the same
  // command; RunSweep in the child finds one run through the environment (IsIsolatedRunChild,
  // isolated_run.h) and sends its record back through a pipe.
  bool isolate = false;
  double run_timeout_s = 600;
  std::vector<std::string> child_command;  // with isolate: this process's argv
};

// Flies (or solves) one run and returns its record; may throw: the runner records the error
// as a failed run and goes on.
using RunFunction = std::function<nlohmann::json(const RunSpec&)>;

struct SweepSummary {
  int total = 0;    // runs in this shard
  int skipped = 0;  // already recorded (resume)
  int ran = 0;
  int failed = 0;   // unsuccessful runs among those ran (errors included)
  int errors = 0;   // runs that threw
  double wall_s = 0;
};

// Runs every run of the shard not yet recorded, `jobs` at a time (in child processes when
// options.isolate). Each finished record, with
// the run's identity (key, config_hash, scene, world_seed, run_seed, run_index, planner,
// initializer) merged in, is appended to out_dir/runs.jsonl and fsync'ed, so a crash or kill
// loses at most the runs in progress. out_dir/sweep.json holds the resolved config and where it
// ran. Without `resume`, an existing runs.jsonl is an error (nothing is overwritten).
SweepSummary RunSweep(const SweepConfig& config, const SweepOptions& options,
                      const RunFunction& run, std::ostream& progress);

// "K/N" into options->shard_index and shard_count; an InputError naming `flag` otherwise.
void ParseShard(const std::string& text, const std::string& flag, SweepOptions* options);

// The two lines a sweep ends with: "sweep NAME: R runs in S s (K already recorded), F
// unsuccessful, E errors" and "wrote OUT/runs.jsonl".
std::string SweepSummaryText(const SweepConfig& config, const SweepSummary& summary,
                             const std::string& out_dir);

// Where the sweep ran: git revision, build type, host, CPU.
nlohmann::json RunEnvironment();

}  // namespace warmstart::sweep
