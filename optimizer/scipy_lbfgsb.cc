#include "optimizer/scipy_lbfgsb.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace warmstart::optimizer {

namespace {

// L-BFGS-B's line-search constants (lnsrlb).
constexpr double kFtol = 1e-3;  // sufficient decrease
constexpr double kGtol = 0.9;   // curvature
constexpr double kXtol = 0.1;   // relative width of the bracket
constexpr double kStepMax = 1e10;
constexpr double kExtrapolateLower = 1.1, kExtrapolateUpper = 4.0;

// The safeguarded step of Moré and Thuente (1994), section 4: from the best step stx (value fx,
// derivative dx), the other end of the interval sty and the trial stp, the next trial, keeping
// it within [step_min, step_max]; updates the interval and `bracketed`.
struct StepInterval {
  double stx = 0, fx = 0, dx = 0;
  double sty = 0, fy = 0, dy = 0;
  bool bracketed = false;
};

double CubicMinimizerTerm(double theta, double a, double b) {
  const double s = std::max({std::abs(theta), std::abs(a), std::abs(b)});
  return s * std::sqrt(std::max(0.0, (theta / s) * (theta / s) - (a / s) * (b / s)));
}

// The four cases of the step, Moré and Thuente's, from the interval v and the trial (stp, fp, dp).
// Case 1, fp > fx: a higher value, so the minimum is bracketed: the cubic step, or halfway to the
// quadratic one.
double HigherValueStep(const StepInterval& v, double stp, double fp, double dp) {
  const double theta = 3 * (v.fx - fp) / (stp - v.stx) + v.dx + dp;
  double gamma = CubicMinimizerTerm(theta, v.dx, dp);
  if (stp < v.stx) gamma = -gamma;
  const double p = (gamma - v.dx) + theta;
  const double q = ((gamma - v.dx) + gamma) + dp;
  const double cubic = v.stx + (p / q) * (stp - v.stx);
  const double quadratic =
      v.stx + ((v.dx / ((v.fx - fp) / (stp - v.stx) + v.dx)) / 2) * (stp - v.stx);
  return std::abs(cubic - v.stx) < std::abs(quadratic - v.stx)
             ? cubic
             : cubic + (quadratic - cubic) / 2;
}

// Case 2: a lower value, derivatives of opposite sign: bracketed; the step farther from stp.
double OppositeSignStep(const StepInterval& v, double stp, double fp, double dp) {
  const double theta = 3 * (v.fx - fp) / (stp - v.stx) + v.dx + dp;
  double gamma = CubicMinimizerTerm(theta, v.dx, dp);
  if (stp > v.stx) gamma = -gamma;
  const double p = (gamma - dp) + theta;
  const double q = ((gamma - dp) + gamma) + v.dx;
  const double cubic = stp + (p / q) * (v.stx - stp);
  const double secant = stp + (dp / (dp - v.dx)) * (v.stx - stp);
  return std::abs(cubic - stp) > std::abs(secant - stp) ? cubic : secant;
}

// Case 3: a lower value, same sign, smaller derivative: the cubic step if it goes the right way.
double SmallerDerivativeStep(const StepInterval& v, double stp, double fp, double dp,
                             double step_min, double step_max) {
  const double theta = 3 * (v.fx - fp) / (stp - v.stx) + v.dx + dp;
  double gamma = CubicMinimizerTerm(theta, v.dx, dp);
  if (stp > v.stx) gamma = -gamma;
  const double p = (gamma - dp) + theta;
  const double q = (gamma + (v.dx - dp)) + gamma;
  const double r = p / q;
  double cubic;
  if (r < 0 && gamma != 0) {
    cubic = stp + r * (v.stx - stp);
  } else {
    cubic = stp > v.stx ? step_max : step_min;
  }
  const double secant = stp + (dp / (dp - v.dx)) * (v.stx - stp);
  double next;
  if (v.bracketed) {
    next = std::abs(cubic - stp) < std::abs(secant - stp) ? cubic : secant;
    next = stp > v.stx ? std::min(stp + 0.66 * (v.sty - stp), next)
                       : std::max(stp + 0.66 * (v.sty - stp), next);
  } else {
    next = std::abs(cubic - stp) > std::abs(secant - stp) ? cubic : secant;
    next = std::max(step_min, std::min(step_max, next));
  }
  return next;
}

// Case 4: a lower value, same sign, derivative not smaller: the cubic through stp and sty, or a
// limit.
double LargerDerivativeStep(const StepInterval& v, double stp, double fp, double dp,
                            double step_min, double step_max) {
  if (v.bracketed) {
    const double theta = 3 * (fp - v.fy) / (v.sty - stp) + v.dy + dp;
    double gamma = CubicMinimizerTerm(theta, v.dy, dp);
    if (stp > v.sty) gamma = -gamma;
    const double p = (gamma - dp) + theta;
    const double q = ((gamma - dp) + gamma) + v.dy;
    return stp + (p / q) * (v.sty - stp);
  }
  return stp > v.stx ? step_max : step_min;
}

// The new interval: the trial replaces the end it improves on.
void UpdateInterval(StepInterval* in, double stp, double fp, double dp, double sign) {
  StepInterval& v = *in;
  if (fp > v.fx) {
    v.sty = stp;
    v.fy = fp;
    v.dy = dp;
  } else {
    if (sign < 0) {
      v.sty = v.stx;
      v.fy = v.fx;
      v.dy = v.dx;
    }
    v.stx = stp;
    v.fx = fp;
    v.dx = dp;
  }
}

double SafeguardedStep(StepInterval* in, double stp, double fp, double dp, double step_min,
                       double step_max) {
  StepInterval& v = *in;
  const double sign = dp * (v.dx / std::abs(v.dx));
  double next = 0;
  if (fp > v.fx) {
    next = HigherValueStep(v, stp, fp, dp);
    v.bracketed = true;
  } else if (sign < 0) {
    next = OppositeSignStep(v, stp, fp, dp);
    v.bracketed = true;
  } else if (std::abs(dp) < std::abs(v.dx)) {
    next = SmallerDerivativeStep(v, stp, fp, dp, step_min, step_max);
  } else {
    next = LargerDerivativeStep(v, stp, fp, dp, step_min, step_max);
  }
  UpdateInterval(&v, stp, fp, dp, sign);
  return next;
}

// MINPACK-2's dcsrch: the Moré-Thuente search for a step meeting the strong Wolfe conditions,
// one trial at a time.
class MoreThuenteSearch {
 public:
  enum class Outcome { kEvaluate, kConverged, kWarning };

  MoreThuenteSearch(double f0, double g0, double first_step) : step_(first_step) {
    f_init_ = f0;
    g_init_ = g0;
    g_test_ = kFtol * g0;
    width_ = kStepMax;
    width_before_ = 2 * width_;
    v_.fx = v_.fy = f0;
    v_.dx = v_.dy = g0;
    step_min_ = 0;
    step_max_ = step_ + kExtrapolateUpper * step_;
  }

  double step() const { return step_; }

  // Takes the value f and directional derivative g at step(); says whether to stop, or sets
  // the next trial step.
  Outcome Take(double f, double g) {
    if (!std::isfinite(f) || !std::isfinite(g)) {
      step_max_ = step_;
      step_ = v_.stx + 0.5 * (step_ - v_.stx);
      return Outcome::kEvaluate;
    }
    const double f_test = f_init_ + step_ * g_test_;
    if (stage_ == 1 && f <= f_test && g >= 0) stage_ = 2;
    Outcome outcome = Outcome::kEvaluate;
    if (v_.bracketed && (step_ <= step_min_ || step_ >= step_max_)) outcome = Outcome::kWarning;
    if (v_.bracketed && step_max_ - step_min_ <= kXtol * step_max_) outcome = Outcome::kWarning;
    if (step_ == kStepMax && f <= f_test && g <= g_test_) outcome = Outcome::kWarning;
    if (step_ == 0 && (f > f_test || g >= g_test_)) outcome = Outcome::kWarning;
    if (f <= f_test && std::abs(g) <= kGtol * (-g_init_)) outcome = Outcome::kConverged;
    if (outcome != Outcome::kEvaluate) return outcome;

    if (stage_ == 1 && f <= v_.fx && f > f_test) {
      // The modified function psi(stp) = f(stp) - f0 - ftol g0 stp, until a step meets the
      // sufficient decrease with a non-negative derivative.
      StepInterval modified = v_;
      modified.fx -= v_.stx * g_test_;
      modified.fy -= v_.sty * g_test_;
      modified.dx -= g_test_;
      modified.dy -= g_test_;
      const double next = SafeguardedStep(&modified, step_, f - step_ * g_test_, g - g_test_,
                                          step_min_, step_max_);
      v_ = modified;
      v_.fx += v_.stx * g_test_;
      v_.fy += v_.sty * g_test_;
      v_.dx += g_test_;
      v_.dy += g_test_;
      step_ = next;
    } else {
      step_ = SafeguardedStep(&v_, step_, f, g, step_min_, step_max_);
    }
    if (v_.bracketed) {
      if (std::abs(v_.sty - v_.stx) >= 0.66 * width_before_) {
        step_ = v_.stx + 0.5 * (v_.sty - v_.stx);
      }
      width_before_ = width_;
      width_ = std::abs(v_.sty - v_.stx);
      step_min_ = std::min(v_.stx, v_.sty);
      step_max_ = std::max(v_.stx, v_.sty);
    } else {
      step_min_ = step_ + kExtrapolateLower * (step_ - v_.stx);
      step_max_ = step_ + kExtrapolateUpper * (step_ - v_.stx);
    }
    step_ = std::clamp(step_, 0.0, kStepMax);
    if ((v_.bracketed && (step_ <= step_min_ || step_ >= step_max_)) ||
        (v_.bracketed && step_max_ - step_min_ <= kXtol * step_max_)) {
      step_ = v_.stx;
    }
    return Outcome::kEvaluate;
  }

 private:
  double step_;
  double f_init_ = 0, g_init_ = 0, g_test_ = 0;
  double width_ = 0, width_before_ = 0;
  double step_min_ = 0, step_max_ = 0;
  int stage_ = 1;
  StepInterval v_;
};

// The L-BFGS correction pairs and the product -H g (two-loop recursion, H0 = I / theta).
class CorrectionPairs {
 public:
  explicit CorrectionPairs(int memory) : memory_(memory) {}
  bool empty() const { return s_.empty(); }
  void Clear() {
    s_.clear();
    y_.clear();
  }
  void Add(const Eigen::VectorXd& s, const Eigen::VectorXd& y) {
    if (static_cast<int>(s_.size()) == memory_) {
      s_.pop_front();
      y_.pop_front();
    }
    s_.push_back(s);
    y_.push_back(y);
  }
  Eigen::VectorXd Direction(const Eigen::VectorXd& g) const {
    const int k = static_cast<int>(s_.size());
    Eigen::VectorXd q = -g;
    std::vector<double> alpha(k), rho(k);
    for (int i = k - 1; i >= 0; --i) {
      rho[i] = 1.0 / y_[i].dot(s_[i]);
      alpha[i] = rho[i] * s_[i].dot(q);
      q -= alpha[i] * y_[i];
    }
    q *= s_.back().dot(y_.back()) / y_.back().squaredNorm();
    for (int i = 0; i < k; ++i) {
      const double beta = rho[i] * y_[i].dot(q);
      q += (alpha[i] - beta) * s_[i];
    }
    return q;
  }

 private:
  int memory_;
  std::deque<Eigen::VectorXd> s_, y_;
};

// The first trial step of a line search: 1 / |d| for the first, 1 for later ones, or the scaled
// step (the previous accepted step times previous_slope / slope) when asked for.
double FirstTrialStep(const ScipyLbfgsbSettings& settings, int iterations, const Eigen::VectorXd& d,
                      double slope, double previous_step, double previous_slope) {
  double first_step = 1.0;
  if (iterations == 0) {
    first_step = std::min(1.0 / d.norm(), kStepMax);
  } else if (settings.scaled_first_step && previous_slope < 0 && slope < 0) {
    first_step = std::min(previous_step * previous_slope / slope, kStepMax);
  }
  return first_step;
}

// A line search's trial point: x + step d, its cost and gradient.
struct Trial {
  Eigen::VectorXd x, g;
  double f = 0;
  double step = 0;
};

// The search: trial points x + step d until dcsrch converges or warns, at most max_line_search.
// Returns whether it accepted one, left in *trial; counts the evaluations into *evaluations.
bool SearchLine(const CostAndGradient& cost, int max_line_search, const Eigen::VectorXd& x,
                double f, const Eigen::VectorXd& d, double slope, double first_step, Trial* trial,
                int* evaluations) {
  MoreThuenteSearch search(f, slope, first_step);
  for (int trials = 0; trials < max_line_search; ++trials) {
    trial->step = search.step();
    trial->x = x + trial->step * d;
    trial->f = cost(trial->x, trial->g);
    ++*evaluations;
    const double trial_slope = trial->g.allFinite() ? trial->g.dot(d)
                                                    : std::numeric_limits<double>::quiet_NaN();
    if (search.Take(trial->f, trial_slope) != MoreThuenteSearch::Outcome::kEvaluate) return true;
  }
  return false;
}

bool Stop(ScipyLbfgsbResult* result, StopReason reason, const char* message) {
  result->reason = reason;
  result->message = message;
  return true;
}

// The tests after an accepted step (f_old to f, gradient g), in SciPy's order; true when one
// ends the solve, with its reason in *result.
bool StopsAfterStep(const ScipyLbfgsbSettings& settings, double f_old, double f,
                    const Eigen::VectorXd& g, ScipyLbfgsbResult* result) {
  if (result->iterations >= settings.max_iterations) {
    return Stop(result, StopReason::kMaxIterations, "STOP: TOTAL NO. of ITERATIONS REACHED LIMIT");
  }
  if (g.lpNorm<Eigen::Infinity>() <= settings.pgtol) {
    return Stop(result, StopReason::kGradient, "CONVERGENCE: NORM_OF_PROJECTED_GRADIENT_<=_PGTOL");
  }
  if (f_old - f <= settings.ftol * std::max({std::abs(f_old), std::abs(f), 1.0})) {
    return Stop(result, StopReason::kRelativeCost,
                "CONVERGENCE: REL_REDUCTION_OF_F_<=_FACTR*EPSMCH");
  }
  return false;
}

}  // namespace

ScipyLbfgsbResult MinimizeScipyLbfgsb(const CostAndGradient& cost,
                                      const ScipyLbfgsbSettings& settings, Eigen::VectorXd* x_io,
                                      double* fx_out, const IterateCallback& on_iterate) {
  ScipyLbfgsbResult result;
  Eigen::VectorXd& x = *x_io;
  Eigen::VectorXd g(x.size());
  double f = cost(x, g);
  ++result.evaluations;
  *fx_out = f;
  if (!std::isfinite(f) || !g.allFinite()) {
    Stop(&result, StopReason::kNonFinite, "the cost or its gradient is not finite at x0");
    return result;
  }
  if (x.size() == 0 || g.lpNorm<Eigen::Infinity>() <= settings.pgtol) {
    Stop(&result, StopReason::kGradient, "CONVERGENCE: NORM_OF_PROJECTED_GRADIENT_<=_PGTOL");
    return result;
  }
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  CorrectionPairs pairs(settings.memory);
  Trial trial;
  trial.x.resize(x.size());
  trial.g.resize(x.size());
  double previous_step = 0, previous_slope = 0;  // of the last accepted search
  for (;;) {
    const Eigen::VectorXd d = pairs.empty() ? Eigen::VectorXd(-g) : pairs.Direction(g);
    const double slope = g.dot(d);
    const double first_step =
        FirstTrialStep(settings, result.iterations, d, slope, previous_step, previous_slope);
    const bool accepted = slope < 0 && SearchLine(cost, settings.max_line_search, x, f, d, slope,
                                                  first_step, &trial, &result.evaluations);
    if (!accepted) {
      if (pairs.empty()) {
        Stop(&result, StopReason::kLineSearchFailed, "ABNORMAL_TERMINATION_IN_LNSRCH");
        return result;
      }
      pairs.Clear();  // L-BFGS-B's RESTART_FROM_LNSRCH: steepest descent from the same x
      continue;
    }
    const double f_old = f;
    const Eigen::VectorXd s = trial.x - x;
    const Eigen::VectorXd y = trial.g - g;
    x = trial.x;
    g = trial.g;
    f = trial.f;
    *fx_out = f;
    ++result.iterations;
    if (on_iterate) on_iterate(f, g);
    if (StopsAfterStep(settings, f_old, f, g, &result)) return result;
    const double curvature = s.dot(y);
    if (curvature > kEps * (-slope * trial.step)) pairs.Add(s, y);
    previous_step = trial.step;
    previous_slope = slope;
  }
}

}  // namespace warmstart::optimizer
