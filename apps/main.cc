// The warmstart command-line tool: the built-in initializers, then the command line (apps/cli.h).
#include <iostream>
#include <string>
#include <vector>

#include "apps/builtin_initializers.h"
#include "apps/cli.h"

int main(int argc, char** argv) {
  warmstart::InitializerRegistry registry;
  try {
    warmstart::RegisterBuiltinInitializers(&registry);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return warmstart::apps::RunCli(std::vector<std::string>(argv, argv + argc), registry);
}
