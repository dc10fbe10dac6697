#pragma once

// `warmstart solve` with several initializers (--initializer a,b,c or --all): each solves the
// same problem; one table (or one warmstart.solve-comparison/1 object) compares them.

#include "apps/solve.h"
#include "planning/registry.h"

namespace warmstart::apps {

// Solves the problem of `setup` with each initializer of opt.initializer (or every registered
// one with opt.all), then writes --output and --svg and prints the table (or --json). The exit
// code: 0 when every one of them ran (a rejected plan is a result in the table), 1 when none did.
int RunSolveComparison(const SolveOptions& opt, const SolveSetup& setup,
                       const InitializerRegistry& registry);

}  // namespace warmstart::apps
