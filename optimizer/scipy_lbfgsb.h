#pragma once

// SciPy's L-BFGS-B without bounds (the reference implementation's solver), as a function.

#include <functional>
#include <string>

#include <Eigen/Core>

#include "optimizer/stop_reason.h"

namespace warmstart::optimizer {

// SciPy's `minimize(method="L-BFGS-B")` without bounds, written from its documentation and the
// L-BFGS-B 3.0 algorithm it wraps (Byrd, Lu, Nocedal, Zhu 1995; Morales, Nocedal 2011), so that
// this project can run the paper's reference solver. Without bounds L-BFGS-B is L-BFGS with:
// - direction -g while no correction pairs are held, else -H g with H the L-BFGS inverse of the
//   compact matrix B0 = theta I, theta = y.y / s.y of the newest pair (a pair with
//   s.y <= eps * (-g.d) step is skipped);
// - the first line search's first trial step 1 / |d|_2, every later one 1;
// - the Moré-Thuente line search (MINPACK-2 dcsrch) with ftol 1e-3, gtol 0.9, xtol 0.1,
//   stpmin 0, stpmax 1e10; a search that would need trial max_line_search + 1, or whose
//   direction is not a descent direction, restores the iterate and, when pairs are held,
//   drops them all and restarts from -g; with none held the solve ends "line_search_failed";
//   a search that ends on a dcsrch warning (rounding, xtol, stpmax) accepts its last trial;
// - after each accepted step (iterations += 1, SciPy's `nit`), in SciPy's order: the
//   iteration limit, then |g|_inf <= pgtol ("gradient"), then
//   (f_old - f) <= ftol max(|f_old|, |f|, 1) ("relative_cost"); x0 itself is tested against
//   pgtol first (0 iterations).
// Not taken from SciPy: maxfun (the reference sets it to 15000, never reached here), and a
// trial with a non-finite cost, which dcsrch has no rule for: it halves the step towards the
// best trial and does not count as a bracket.
struct ScipyLbfgsbSettings {
  int memory = 10;            // maxcor
  int max_iterations = 15000; // maxiter
  double ftol = 1e-4;         // `tol` sets ftol ...
  double pgtol = 1e-4;        // ... and gtol (pgtol)
  int max_line_search = 20;   // maxls
  bool scaled_first_step = false;  // later searches start at the previous step times
                                   // g_{k-1}.d_{k-1} / g_k.d_k instead of 1 (not SciPy's)
};

struct ScipyLbfgsbResult {
  StopReason reason = StopReason::kInvalidInput;
  int iterations = 0;  // accepted steps (SciPy's nit)
  int evaluations = 0;  // calls of the cost (SciPy's nfev)
  std::string message;  // SciPy's wording of the reason
};

// Cost at x; writes the gradient into grad (resized to x.size()).
using CostAndGradient = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;

// Called after every accepted step (iteration) with the new iterate's cost and gradient.
using IterateCallback = std::function<void(double f, const Eigen::VectorXd& grad)>;

// Minimises from *x; on return *x and *fx hold the last accepted iterate (x0 when none was).
// `on_iterate`, when set, sees every iterate after x0; it changes nothing.
ScipyLbfgsbResult MinimizeScipyLbfgsb(const CostAndGradient& cost,
                                      const ScipyLbfgsbSettings& settings, Eigen::VectorXd* x,
                                      double* fx, const IterateCallback& on_iterate = {});

}  // namespace warmstart::optimizer
