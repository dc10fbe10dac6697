#include "apps/commands.h"

namespace warmstart::apps {

void AddSolveCommand(CLI::App* app, int* exit_code) {
  auto* cmd = app->add_subcommand("solve", "Optimize one planning problem (warmstart.problem/1)");
  cmd->callback([exit_code] { *exit_code = 1; });
}

}  // namespace warmstart::apps
