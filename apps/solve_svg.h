#pragma once

// `warmstart solve --svg`: a top view of the problem's map with every initializer's initial
// guesses (dashed) and solution (solid), axes in metres, a title and a legend.

#include <string>
#include <vector>

#include "apps/solve.h"

namespace warmstart::apps {

// The figure: worlds::TopViewSvg of the problem's world (at 1 px per m, so that its pixels are
// metres from the bounds' corner), with the curves drawn into its world-frame group, nested in
// a frame that crops it to the solves, adds axes in metres, a title and a legend.
std::string SolveSvg(const SolveSetup& s, const std::vector<SolveRun>& runs);

// Writes SolveSvg to `path` (--svg) and says so on stderr.
void WriteSolveSvg(const std::string& path, const SolveSetup& s, const std::vector<SolveRun>& runs);

}  // namespace warmstart::apps
