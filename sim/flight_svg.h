#pragma once

// The SVG top view of one flight (`fly --svg`): the world's top view with the flown path, the
// reference path, the plans and the initial guesses drawn in.

#include <string>

#include "sim/flight.h"
#include "worlds/world.h"

namespace warmstart::sim {

// Top view, a standalone SVG: obstacles, start and goal, the flown path, the desired (reference)
// path, each planned trajectory (accepted blue, rejected red), initial guesses dashed; framed by a
// title naming scene, seed, planner and run seed (id "title"), axes with ticks in metres (id
// "axes"), a legend (id "legend", one entry id "legend-<class>" per drawn class) and a scale bar
// (id "scale-bar").
std::string FlightSvg(const worlds::World& world, const FlightTrace& trace,
                      const FlightInfo& info);

}  // namespace warmstart::sim
