// Sweeps (the `sweep` command's library calls, with the package's registry) and the rest of the
// command line in-process (run_cli: what `report` and the other file-writing commands use).
#include <iostream>
#include <mutex>
#include <sstream>

#include <pybind11/stl.h>

#include "apps/cli.h"
#include "benchmarks/sweep/flight_runner.h"
#include "benchmarks/sweep/solves_runner.h"
#include "benchmarks/sweep/sweep_runner.h"
#include "common/error.h"
#include "python/bindings.h"

namespace warmstart::python {
namespace {

// Writes to two stream buffers (the real stderr and a capture).
class TeeBuffer : public std::streambuf {
 public:
  TeeBuffer(std::streambuf* a, std::streambuf* b) : a_(a), b_(b) {}

 protected:
  int overflow(int c) override {
    if (c == EOF) return !EOF;
    const int ra = a_->sputc(static_cast<char>(c)), rb = b_->sputc(static_cast<char>(c));
    return ra == EOF || rb == EOF ? EOF : c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    a_->sputn(s, n);
    return b_->sputn(s, n);
  }
  int sync() override { return a_->pubsync() | b_->pubsync(); }

 private:
  std::streambuf* a_;
  std::streambuf* b_;
};

// The command line in this process: its stdout captured, its stderr shown and captured.
// std::cout and std::cerr are process-wide, so one call at a time.
py::tuple RunCliCaptured(const std::vector<std::string>& arguments) {
  static std::mutex one_at_a_time;
  std::vector<std::string> argv = {"warmstart"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  const InitializerRegistry registry = PackageRegistry();  // copied with the GIL held
  std::ostringstream out, err;
  int code = 0;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(one_at_a_time);
    TeeBuffer tee(std::cerr.rdbuf(), err.rdbuf());
    std::streambuf* const old_out = std::cout.rdbuf(out.rdbuf());
    std::streambuf* const old_err = std::cerr.rdbuf(&tee);
    code = apps::RunCli(argv, registry);
    std::cout.rdbuf(old_out);
    std::cerr.rdbuf(old_err);
  }
  return py::make_tuple(code, out.str(), err.str());
}

py::dict RunSweepFromPython(py::object config, const std::string& out_dir, int jobs, bool resume,
                            const std::string& shard) {
  const sweep::SweepConfig sweep_config =
      py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")
          ? sweep::LoadSweepConfig(py::str(config))
          : sweep::SweepConfigFromJson(PythonToJson(config, "config"), "config");
  sweep::SweepOptions options;
  options.out_dir = out_dir;
  options.jobs = jobs;
  options.resume = resume;
  sweep::ParseShard(shard, "shard", &options);
  if (jobs < 1) throw InputError("jobs: expected an integer >= 1, got " + std::to_string(jobs));
  const InitializerRegistry registry = PackageRegistry();  // copied with the GIL held
  sweep::SweepSummary summary;
  {
    // The runs take the GIL only inside Python initializers' calls.
    py::gil_scoped_release release;
    const sweep::RunFunction run = sweep_config.experiment == "solves"
                                       ? sweep::MakeSolvesRunFunction(sweep_config, registry)
                                       : sweep::MakeFlightRunFunction(sweep_config, registry);
    summary = sweep::RunSweep(sweep_config, options, run, std::cerr);
    std::cerr << sweep::SweepSummaryText(sweep_config, summary, out_dir);
  }
  py::dict out;
  out["name"] = sweep_config.name;
  out["out"] = out_dir;
  out["total"] = summary.total;
  out["skipped"] = summary.skipped;
  out["ran"] = summary.ran;
  out["failed"] = summary.failed;
  out["errors"] = summary.errors;
  out["wall_s"] = summary.wall_s;
  return out;
}

}  // namespace

void BindCli(py::module_& m) {
  m.def("run_cli", &RunCliCaptured, py::arg("arguments"),
        "runs `warmstart ARGUMENTS...` in this process with the package's registry; returns "
        "(exit code, stdout, stderr)");
  m.def("sweep", &RunSweepFromPython, py::arg("config"), py::arg("out"), py::arg("jobs") = 2,
        py::arg("resume") = false, py::arg("shard") = "1/1",
        "runs a sweep (a warmstart.sweep/1 file or dict) into `out`; returns its summary");
}

}  // namespace warmstart::python
