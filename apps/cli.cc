// The command line as a function (apps/cli.h): the top-level options, plugins, subcommands.
#include "apps/cli.h"

#include <dlfcn.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>
#include "apps/commands.h"
#include "common/error.h"
#include "warmstart_version.h"

namespace {

// Plugins must be loaded before the subcommands run (and before CLI11 parses their options), so
// --plugin is read ahead of CLI11, wherever it stands: before or after the subcommand.
std::vector<std::string> PluginPaths(const std::vector<std::string>& argv) {
  std::vector<std::string> paths;
  for (size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == "--plugin" && i + 1 < argv.size()) {
      paths.push_back(argv[++i]);
    } else if (argv[i].rfind("--plugin=", 0) == 0) {
      paths.push_back(argv[i].substr(9));
    }
  }
  return paths;
}

}  // namespace

const char* warmstart::apps::WarmstartVersion() {
  return WARMSTART_VERSION "+" WARMSTART_GIT_REVISION;
}

namespace {

// The top-level options, the version and the footer shared by every --help.
void ConfigureApp(CLI::App* app, std::vector<std::string>* plugin_paths) {
  app->require_subcommand(1);
  // The same string as the Python package's warmstart.__version__.
  app->set_version_flag("--version", std::string("warmstart ") + warmstart::apps::WarmstartVersion());
  // Every option's --help line shows its default (subcommands inherit this).
  app->option_defaults()->always_capture_default();
  app->footer(
      "Exit codes: 0 done; 1 a flight, solve or check did not succeed (recorded, e.g. fly's "
      "failed flight, stress's crash counts), or an internal error; 2 bad input (a malformed "
      "file, flag or value: the message names the file or flag, the key and what was "
      "expected).");
  app->add_option("--plugin", *plugin_paths,
                  "shared library defining warmstart_register_initializers (repeatable)");
}

// Every subcommand group. The subcommands that make initializers take --plugin after their name
// too (`warmstart list --plugin LIB`); PluginPaths has loaded the libraries already, so CLI11
// only accepts it there (into `subcommand_plugin_paths`).
void AddSubcommands(CLI::App* app, warmstart::apps::AppContext* context, int* exit_code,
                    std::vector<std::string>* subcommand_plugin_paths) {
  warmstart::apps::AddSolveCommand(app, context, exit_code);
  warmstart::apps::AddFlyCommand(app, context, exit_code);
  warmstart::apps::AddListCommand(app, context, exit_code);
  warmstart::apps::AddWorldCommands(app, exit_code);
  warmstart::apps::AddRenderCommand(app, exit_code);
  warmstart::apps::AddReportCommand(app, exit_code);
  warmstart::apps::AddMapCommand(app, exit_code);
  warmstart::apps::AddSweepCommand(app, context, exit_code);
  warmstart::apps::AddStressCommand(app, context, exit_code);
  warmstart::apps::AddLearningCommands(app, context, exit_code);
  for (const char* name : {"solve", "fly", "list", "sweep", "stress", "dataset"}) {
    app->get_subcommand(name)->add_option(
        "--plugin", *subcommand_plugin_paths,
        "shared library defining warmstart_register_initializers (repeatable; also accepted "
        "before the subcommand)");
  }
}

}  // namespace

namespace warmstart::apps {

namespace {

std::vector<std::string> PythonPluginCandidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("WARMSTART_PYTHON_PLUGIN"); env != nullptr && *env) {
    paths.push_back(env);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
#ifdef WARMSTART_PYTHON_PLUGIN_INSTALL_SUBDIR
  if (!ec) {
    paths.push_back((exe.parent_path().parent_path() / WARMSTART_PYTHON_PLUGIN_INSTALL_SUBDIR /
                     "libwarmstart_python_plugin.so")
                        .string());
  }
#endif
#ifdef WARMSTART_PYTHON_PLUGIN_BUILD_PATH
  paths.push_back(WARMSTART_PYTHON_PLUGIN_BUILD_PATH);
#endif
  return paths;
}

void LoadPythonFile(const std::string& path, InitializerRegistry* registry) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such Python file");
  std::string tried;
  for (const std::string& library : PythonPluginCandidates()) {
    if (!std::filesystem::exists(library)) {
      tried += (tried.empty() ? "" : ", ") + library;
      continue;
    }
    void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) throw InputError(library + ": cannot load: " + dlerror());
    using Register = void (*)(InitializerRegistry*, const char*);
    auto fn = reinterpret_cast<Register>(dlsym(handle, "warmstart_register_python_initializers"));
    if (fn == nullptr) throw InputError(library + ": not the Python plugin library");
    fn(registry, path.c_str());  // the library and its interpreter stay loaded
    return;
  }
  throw InputError(path + ": Python initializers need the Python package's "
                   "libwarmstart_python_plugin.so (built with python3-pybind11); tried " + tried +
                   "; set WARMSTART_PYTHON_PLUGIN to its path");
}

}  // namespace

void LoadPlugin(const std::string& path, InitializerRegistry* registry) {
  const bool python = path.size() > 3 && path.compare(path.size() - 3, 3, ".py") == 0;
  if (python) {
    LoadPythonFile(path, registry);
  } else {
    LoadInitializerPlugin(path, registry);
  }
}

int RunCli(const std::vector<std::string>& argv, const InitializerRegistry& builtin_registry) {
  CLI::App app{"warmstart: benchmark harness for learned initialization of drone trajectory "
               "optimization"};
  std::vector<std::string> plugin_paths;
  ConfigureApp(&app, &plugin_paths);
  int exit_code = 0;
  InitializerRegistry registry = builtin_registry;
  try {
    for (const auto& path : PluginPaths(argv)) LoadPlugin(path, &registry);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  AppContext context{registry, {}, argv};
  for (size_t i = 0; i < argv.size(); ++i) context.command_line += (i ? " " : "") + argv[i];
  std::vector<std::string> subcommand_plugin_paths;
  AddSubcommands(&app, &context, &exit_code, &subcommand_plugin_paths);
  // CLI11 takes the arguments after the program name, last first.
  std::vector<std::string> arguments(argv.rbegin(), argv.rend());
  if (!arguments.empty()) arguments.pop_back();
  try {
    app.parse(arguments);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a malformed command line is bad input.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}

}  // namespace warmstart::apps
