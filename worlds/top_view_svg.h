#pragma once

// Top views of worlds as SVG documents (`warmstart world show`).

#include <string>

#include "worlds/world.h"

namespace warmstart::worlds {

// A top view of the world as a standalone SVG document: the bounds (grey frame), every obstacle's
// footprint (boxes as rotated rectangles, cylinders/trees/spheres as discs; a tree's trunk drawn
// inside its crown), the start (green) and the goal (red). World x points right, y up;
// `pixels_per_m` sets the scale.
std::string TopViewSvg(const World& world, double pixels_per_m = 20.0);

// Writes TopViewSvg(world) to `path`; InputError when it cannot be written.
void SaveTopViewSvg(const World& world, const std::string& path);

}  // namespace warmstart::worlds
