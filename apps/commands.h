#pragma once

// The CLI's subcommands: what every command may use (AppContext) and the function by which each
// subcommand group adds itself to the app (one <name>_command.cc each).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "planning/registry.h"

namespace warmstart::apps {

// What every command may use: the initializer registry (built-ins plus --plugin libraries).
struct AppContext {
  const InitializerRegistry& registry;
  std::string command_line;  // argv joined by spaces, for provenance records
  std::vector<std::string> arguments;  // argv, for the child processes of `sweep --isolate`
};

// Each subcommand group adds itself to the app; the callback runs the command and sets the exit
// code through CLI11's exceptions or the returned value in `exit_code`.
void AddSolveCommand(CLI::App* app, AppContext* context, int* exit_code);
// `fly`: one simulated flight with online replanning (sim/flight.h).
void AddFlyCommand(CLI::App* app, AppContext* context, int* exit_code);
// `list`: every registered initializer with its summary and config defaults.
void AddListCommand(CLI::App* app, AppContext* context, int* exit_code);
// `world generate | list | show | import-sdf | stats | diff`.
void AddWorldCommands(CLI::App* app, int* exit_code);
// `sweep CONFIG --out DIR`: every run of a sweep, resumable and shardable.
void AddSweepCommand(CLI::App* app, AppContext* context, int* exit_code);
void AddStressCommand(CLI::App* app, AppContext* context, int* exit_code);
// "0.1.0+<git revision>": the build's version (main.cc, from the generated header).
const char* WarmstartVersion();
// `report`: planning / tracking tables from sweep directories.
void AddReportCommand(CLI::App* app, int* exit_code);
// `train` (the NEO network on a warmstart.dataset/1 directory) and `dataset-info`.
void AddLearningCommands(CLI::App* app, AppContext* context, int* exit_code);
// `render`: one depth image of a world from a pose.
void AddRenderCommand(CLI::App* app, int* exit_code);
// `map`: an occupancy map and ESDF built from depth images rendered at a list of poses.
void AddMapCommand(CLI::App* app, int* exit_code);

}  // namespace warmstart::apps
