#include <iostream>

#include "apps/commands.h"
#include "benchmarks/sweep/flight_runner.h"
#include "benchmarks/sweep/solves_runner.h"
#include "benchmarks/sweep/sweep_runner.h"
#include "common/error.h"

namespace warmstart::apps {

void AddSweepCommand(CLI::App* app, AppContext* context, int* exit_code) {
  struct Options {
    std::string config_file, out_dir, shard = "1/1";
    int jobs = 1;
    bool resume = false;
    bool isolate = false;
    double run_timeout_s = sweep::SweepOptions{}.run_timeout_s;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app->add_subcommand("sweep", "Run a sweep (warmstart.sweep/1): scenes x seeds x planners");
  cmd->add_option("config", opt->config_file, "sweep config file")->required();
  cmd->add_option("--out", opt->out_dir, "output directory (runs.jsonl, sweep.json)")->required();
  cmd->add_option("--jobs", opt->jobs, "flights in parallel");
  cmd->add_flag("--resume", opt->resume, "skip the runs already recorded in --out");
  cmd->add_option("--shard", opt->shard, "run the K-th of N disjoint parts, as K/N");
  cmd->add_flag("--isolate", opt->isolate,
                "run each flight in a child process: a crash is recorded as failure_reason "
                "\"crashed\" (with the signal), a run past --run-timeout as \"timeout\"");
  cmd->add_option("--run-timeout", opt->run_timeout_s,
                  "with --isolate: wall seconds a run may take before it is killed");
  cmd->callback([opt, context, exit_code] {
    const sweep::SweepConfig config = sweep::LoadSweepConfig(opt->config_file);
    sweep::SweepOptions options;
    options.out_dir = opt->out_dir;
    options.jobs = opt->jobs;
    options.resume = opt->resume;
    options.isolate = opt->isolate;
    options.run_timeout_s = opt->run_timeout_s;
    options.child_command = context->arguments;
    sweep::ParseShard(opt->shard, "--shard", &options);
    const sweep::RunFunction run = config.experiment == "solves"
                                       ? sweep::MakeSolvesRunFunction(config, context->registry)
                                       : sweep::MakeFlightRunFunction(config, context->registry);
    const sweep::SweepSummary summary = sweep::RunSweep(config, options, run, std::cerr);
    std::cerr << sweep::SweepSummaryText(config, summary, opt->out_dir);
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
