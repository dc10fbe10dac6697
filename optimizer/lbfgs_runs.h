#pragma once

// The two L-BFGS solvers run on an Objective: LBFGSpp (with line searches that record the
// history and may scale their first step) and SciPy's L-BFGS-B (optimizer/scipy_lbfgsb.h). Each
// fills the iteration count, stop reason, message and status of SolveStats.

#include <Eigen/Core>

#include "optimizer/objective.h"

namespace warmstart::optimizer {

// LBFGSpp from *x (left alone when empty). Returns true when LBFGSpp threw: *x is then the best
// iterate seen, not the last one, and the solve is line_search_failed.
bool RunLbfgspp(const SolverConfig& solver, Objective& objective, Eigen::VectorXd* x,
                double* fx, SolveStats* stats);

// SciPy's L-BFGS-B from *x; the history gets every iterate when `record_history`.
void RunScipyLbfgsb(const SolverConfig& solver, bool record_history, Objective& objective,
                    Eigen::VectorXd* x, double* fx, SolveStats* stats);

// The default solver's stop reason, read off its result: LBFGSpp returns after the gradient
// test, the relative cost test or the iteration limit, in that order, and says not which. The
// gradient test is repeated here; the cost test cannot be (its history is LBFGSpp's), so at the
// iteration limit the limit wins.
StopReason LbfgsppStopReason(const SolverConfig& solver, int iterations, double gradient_norm);

}  // namespace warmstart::optimizer
