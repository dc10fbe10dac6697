#pragma once

// What a flight leaves behind, from its FlightResult, FlightInfo and trace: the
// warmstart.flight/1 record, the record without its wall-clock fields, the one-line summary,
// and the warmstart.flight_trace/1 trace (docs/formats.md). The SVG top view: sim/flight_svg.h.

#include <nlohmann/json.hpp>
#include <string>

#include "sim/flight.h"
#include "sim/flight_config.h"
#include "worlds/world.h"

namespace warmstart::sim {

inline constexpr char kFlightSchema[] = "warmstart.flight/1";

// The warmstart.flight/1 record.
nlohmann::json FlightRecordToJson(const FlightResult& result, const FlightInfo& info,
                                  const FlightConfig& config);
// A record with every wall-clock-dependent field removed (and latency fields too unless the
// latency model is fixed): what must match between two runs with the same seeds.
nlohmann::json WithoutWallClockFields(const nlohmann::json& record);
// One line: success or failure reason, time, length, cost, replans, mean time and iterations.
std::string FlightSummary(const FlightResult& result, const FlightInfo& info);

// warmstart.flight_trace/1 (which flight: scene, world seed, planner, run seed; the world; samples,
// plans, guesses).
nlohmann::json TraceToJson(const FlightTrace& trace, const worlds::World& world,
                           const FlightInfo& info);

}  // namespace warmstart::sim
