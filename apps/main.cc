// The warmstart command-line tool: parses arguments and calls the libraries.
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"warmstart: benchmark harness for learned initialization of drone trajectory "
               "optimization"};
  app.require_subcommand(1);
  int exit_code = 0;
  warmstart::apps::AddSolveCommand(&app, &exit_code);
  warmstart::apps::AddWorldCommands(&app, &exit_code);
  warmstart::apps::AddRenderCommand(&app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const warmstart::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
