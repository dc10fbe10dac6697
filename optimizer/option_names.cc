// The names of the optimizer's enum options, as configs, records and messages spell them.
#include "optimizer/optimizer.h"

namespace warmstart::optimizer {

const char* ToString(SolveStatus status) {
  static const EnumNames<SolveStatus> names = {
      {SolveStatus::kConverged, "converged"},
      {SolveStatus::kMaxIterations, "max_iterations"},
      {SolveStatus::kLineSearchFailed, "line_search_failed"},
      {SolveStatus::kInvalidInput, "invalid_input"},
      {SolveStatus::kNonFiniteCost, "non_finite_cost"}};
  return names.Name(status);
}

const EnumNames<LineSearchKind>& LineSearchKindNames() {
  static const EnumNames<LineSearchKind> names = {
      {LineSearchKind::kBracketing, "bracketing"},
      {LineSearchKind::kBacktrackingArmijo, "backtracking_armijo"},
      {LineSearchKind::kBacktrackingWolfe, "backtracking_wolfe"},
      {LineSearchKind::kNocedalWright, "nocedal_wright"}};
  return names;
}

const EnumNames<PenaltyKind>& PenaltyKindNames() {
  static const EnumNames<PenaltyKind> names = {{PenaltyKind::kCubic, "cubic"},
                                               {PenaltyKind::kSmoothedL1, "smoothed_l1"}};
  return names;
}

const char* ToString(LineSearchKind kind) { return LineSearchKindNames().Name(kind); }

const EnumNames<StopReason>& StopReasonNames() {
  static const EnumNames<StopReason> names = {{StopReason::kGradient, "gradient"},
                                              {StopReason::kRelativeCost, "relative_cost"},
                                              {StopReason::kMaxIterations, "max_iterations"},
                                              {StopReason::kLineSearchFailed, "line_search_failed"},
                                              {StopReason::kNonFinite, "non_finite"},
                                              {StopReason::kInvalidInput, "invalid_input"}};
  return names;
}

const char* ToString(StopReason reason) { return StopReasonNames().Name(reason); }

const EnumNames<SolverAlgorithm>& SolverAlgorithmNames() {
  static const EnumNames<SolverAlgorithm> names = {{SolverAlgorithm::kLbfgspp, "lbfgspp"},
                                                   {SolverAlgorithm::kScipyLbfgsb, "scipy_lbfgsb"}};
  return names;
}

const EnumNames<FirstStep>& FirstStepNames() {
  static const EnumNames<FirstStep> names = {{FirstStep::kUnit, "unit"},
                                             {FirstStep::kScaled, "scaled"}};
  return names;
}

const EnumNames<SampleRule>& SampleRuleNames() {
  static const EnumNames<SampleRule> names = {{SampleRule::kTrapezoid, "trapezoid"},
                                              {SampleRule::kFixedStep, "fixed_step"}};
  return names;
}

const EnumNames<DistanceSource>& DistanceSourceNames() {
  static const EnumNames<DistanceSource> names = {{DistanceSource::kMap, "map"},
                                                  {DistanceSource::kReferenceGrid, "reference_grid"}};
  return names;
}

const EnumNames<TimeGradient>& TimeGradientNames() {
  static const EnumNames<TimeGradient> names = {{TimeGradient::kExact, "exact"},
                                                {TimeGradient::kReference, "reference"}};
  return names;
}

const EnumNames<OptimizerPreset>& OptimizerPresetNames() {
  static const EnumNames<OptimizerPreset> names = {{OptimizerPreset::kDefault, "default"},
                                                   {OptimizerPreset::kReference, "reference"}};
  return names;
}

}  // namespace warmstart::optimizer
