#pragma once

// Mathematical constants, defined once for the whole tree.

namespace warmstart {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace warmstart
