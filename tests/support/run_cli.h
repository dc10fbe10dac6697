#pragma once

// Running the warmstart binary from a test (the test target defines WARMSTART_BINARY), and the
// one-pole problem the CLI tests solve.

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace warmstart::testing {

struct RunResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

inline RunResult RunCli(const std::string& args) {
  const std::string command = std::string(WARMSTART_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// warmstart.problem/1: one pole just off the line from (0, 0, 2) to (5, 0, 2).
inline constexpr char kOnePoleProblem[] = R"({
  "schema": "warmstart.problem/1",
  "world": {"schema": "warmstart.world/1", "name": "one pole", "start": [0, 0, 2], "goal": [5, 0, 2],
            "bounds": {"min": [-2, -4, 0], "max": [8, 4, 5]},
            "obstacles": [{"type": "cylinder", "center": [2.5, 0.1, 2], "radius": 0.4, "height": 4}]},
  "start": {"position": [0, 0, 2], "velocity": [0.5, 0, 0]},
  "target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]}
})";

}  // namespace warmstart::testing
