#pragma once

// One run of a sweep in a child process of its own (`sweep --isolate`): the parent spawns a fresh
// copy of this executable (posix_spawn of /proc/self/exe with the sweep's argv, so nothing of the
// parent's threads or locks is inherited), names the run through the environment and reads the
// run's record back through a pipe. A child that dies of a signal is a "crashed" run, one still
// running after the wall timeout a "timeout" (SIGKILLed); the sweep goes on.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "benchmarks/sweep/sweep_config.h"

namespace warmstart::sweep {

// True in a child started by an isolated sweep: RunSweep runs that one run and exits, so a
// command that does other work before RunSweep (`stress`) skips it when this is true.
bool IsIsolatedRunChild();

// The record of a run that did not produce one of its own (`reason`: error, crashed, timeout).
nlohmann::json FailureRecord(const std::string& schema, const std::string& reason,
                             const std::string& error);

// In the child: runs the run of `config` named by the environment, writes its record (or an
// error record) back to the parent and exits without returning.
[[noreturn]] void RunIsolatedChild(const SweepConfig& config,
                                   const std::function<nlohmann::json(const RunSpec&)>& run);

// Runs `spec` in a fresh child process (`child_command`: this process's argv) that sends its
// record back through a pipe. A child killed by a signal is a "crashed" run, one still running
// after timeout_s a "timeout" (SIGKILLed).
nlohmann::json RunInChild(const RunSpec& spec, const std::string& schema,
                          const std::vector<std::string>& child_command, double timeout_s);

}  // namespace warmstart::sweep
