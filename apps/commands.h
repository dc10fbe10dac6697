#pragma once

#include <CLI/CLI.hpp>

namespace warmstart::apps {

// Each subcommand group adds itself to the app; the callback runs the command and sets the exit
// code through CLI11's exceptions or the returned value in `exit_code`.
void AddSolveCommand(CLI::App* app, int* exit_code);
// `world generate | list | show | import-sdf`.
void AddWorldCommands(CLI::App* app, int* exit_code);
// `render`: one depth image of a world from a pose.
void AddRenderCommand(CLI::App* app, int* exit_code);

}  // namespace warmstart::apps
