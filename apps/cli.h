#pragma once

// The warmstart command line as a function: what main() runs, and what the Python package runs
// for `sweep` and `report`, so that both take the same options, defaults and errors.

#include <string>
#include <vector>

#include "planning/registry.h"

namespace warmstart::apps {

// Parses and runs `argv` (argv[0] is the program name) with the initializers of `registry` plus
// those of the --plugin libraries argv names. Returns the exit code: 0 done; 1 a flight, solve
// or check did not succeed, or an internal error; 2 bad input. Errors are printed to std::cerr
// as "error: MESSAGE".
int RunCli(const std::vector<std::string>& argv, const InitializerRegistry& registry);

// `--plugin PATH`: a C++ plugin library (LoadInitializerPlugin), or a Python file (*.py) whose
// @warmstart.initializer classes join the registry (run in an interpreter started in this
// process by the Python package's libwarmstart_python_plugin.so, looked up in
// $WARMSTART_PYTHON_PLUGIN, the installed package beside this executable, and the build tree).
// Throws InputError naming the path.
void LoadPlugin(const std::string& path, InitializerRegistry* registry);

}  // namespace warmstart::apps
