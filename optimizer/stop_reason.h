#pragma once

// Why a solve stopped (StopReason) and the names records use for it.

#include "common/config_archive.h"

namespace warmstart::optimizer {

// Why a solve stopped: the test that ended it.
enum class StopReason {
  kGradient,          // "gradient": the gradient test (lbfgspp: 2-norm; scipy_lbfgsb: inf-norm)
  kRelativeCost,      // "relative_cost": the relative cost decrease test
  kMaxIterations,     // "max_iterations": the iteration limit
  kLineSearchFailed,  // "line_search_failed": no acceptable step (SciPy's
                      // ABNORMAL_TERMINATION_IN_LNSRCH)
  kNonFinite,         // "non_finite": the cost or its gradient became NaN/inf
  kInvalidInput,      // "invalid_input": a guess of the wrong shape or with non-finite values
};
const EnumNames<StopReason>& StopReasonNames();
const char* ToString(StopReason reason);

}  // namespace warmstart::optimizer
