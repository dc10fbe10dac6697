"""Replanning time in the hot and cold timing regimes, per run, and the cache benchmark."""
import json
import os
import re

from .formatting import NAN, fmt, is_number, md_cell, num, pct
from .loading import load_table
from .paired import change_text, ci_text, paired
from .solves import solves_cell


def regime_runs(pooled_path, regime):
    """The per-run solves reports beside a pooled one: for hot, neural-solves.json (run 1) and
    neural-solves-hot-K.json; for cold, neural-solves-cold-K.json. [(name, table)]."""
    directory = os.path.dirname(os.path.abspath(pooled_path))
    names = (["neural-solves.json"] if regime == "hot" else []) + sorted(
        f for f in os.listdir(directory) if re.fullmatch(rf"neural-solves-{regime}-[0-9]+\.json", f))
    runs = []
    for name in names:
        path = os.path.join(directory, name)
        if os.path.exists(path):
            runs.append((name, load_table(path, "solves", strict=False)))
    return runs


def regime_rows(regimes, reference, candidates):
    """(table lines, pooled total-time change per (regime, planner)) of the regimes' table."""
    out = []
    results = {}
    for regime, path, table in regimes:
        runs = regime_runs(path, regime)
        for planner in [reference] + candidates:
            c = solves_cell(table, planner)
            if c is None:
                continue
            total = paired(c, "time_vs_reference")
            results[(regime, planner)] = total
            per_run = []
            for _, run in runs:
                rc = paired(solves_cell(run, planner), "time_vs_reference").rc
                if is_number(rc):
                    per_run.append(pct(rc))
            be = c.get("break_even_bootstrap95")
            be_lo, be_hi = (num(be[0]), num(be[1])) if isinstance(be, list) and len(be) == 2 \
                else (NAN, NAN)
            budget = (f"{fmt(1e3 * num(c.get('break_even_ms')), 1)} [{fmt(1e3 * be_lo, 1)}, "
                      f"{fmt(1e3 * be_hi, 1)}]" if planner != reference else "-")
            row = [regime, planner, "reference" if planner == reference else change_text(total),
                   ", ".join(per_run) if planner != reference else "-",
                   fmt(1e3 * num(c.get("init_ms_mean")), 1), fmt(1e3 * num(c.get("opt_ms_mean")), 1),
                   fmt(num(c.get("opt_us_per_iteration")), 2),
                   fmt(num(c.get("minor_faults_mean")), 2),
                   fmt(num(c.get("involuntary_switches_mean")), 2), budget]
            out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    return out, results


def summary_lines(pl, reference, candidates, results):
    """Per candidate, the hot and cold changes and the flights' own change beside them."""
    out = []
    flights = {p: paired(pl.cell("all", p), "replan_time_vs_reference") for p in candidates
               if pl.cell("all", p) is not None}
    lines = []
    for planner in candidates:
        h, c = results.get(("hot", planner)), results.get(("cold", planner))
        f = flights.get(planner)
        if h is None or c is None:
            continue
        lines.append(f"- {planner}: hot {pct(h.rc)} {ci_text(h)}, cold {pct(c.rc)} {ci_text(c)}"
                     + (f", in the flights {pct(f.rc)} {ci_text(f)}" if f is not None else ""))
    out.append(f"Total time per replanning problem against {reference}:\n")
    out.extend(lines)
    out.append("")
    return out


def regimes_note(hot_path, cold_path, reference):
    """The paragraph under the table: both regimes' protocols, the counters, the budget."""
    return (
        f"Sources: hot `{hot_path}` (the solves study's protocol: a warm-up solve, the median of "
        f"5 timed repeats, one pinned CPU, `--jobs 1`), cold `{cold_path}` (one single-shot "
        "solve, unpinned, two sweeps' runs in parallel like the flights, 16 MiB of other data "
        "read and written before every solve so the caches hold what a flight's simulation, "
        "rendering and mapping leave there). Each regime pools 3 independent runs (separate "
        "sweeps, separate processes) of the same 200 problems (40 source flights, at most 5 "
        "problems each); problems pair within a run, and the cluster bootstrap resamples source "
        "flights with all their runs; \"per run\" gives each run's own point estimate. Minor "
        "page faults and involuntary context switches per timed solve come from the solving "
        "thread's getrusage counters; hardware counters (cache misses, cycles) are not "
        "available on this virtual machine (`perf stat` reports them as not supported), so the "
        "cache's share is measured by the eviction itself, not counted. Break-even budget: per "
        f"problem, {reference}'s total time minus the planner's optimizer time, mean with a "
        "cluster bootstrap 95% interval: an initializer faster than that would make the planner "
        "as fast as the reference. The flights' change is the planning study's (each replan a "
        "single shot inside a flight).\n")


def timing_regimes_section(hot_path, hot, cold_path, cold, pl, reference, candidates,
                           cache_benchmark=None):
    """Both timing regimes: per candidate, the pooled change of total time against the
    reference with its interval, each run's point estimate, the initializer and optimizer times,
    the optimizer's cost per iteration, the page faults and involuntary context switches per
    solve, and the break-even initializer budget with its interval; the flights' own
    replanning-time change beside them."""
    out = ["## Replanning time in two regimes: hot and cold\n"]
    regimes = [("hot", hot_path, hot), ("cold", cold_path, cold)]
    out.append(f"| regime | planner | total time vs {reference} (pooled runs) | per run | "
               "initializer (us) | optimizer (us) | optimizer us / iteration | minor faults / "
               "solve | involuntary switches / solve | break-even budget (us) [95%] |")
    out.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows, results = regime_rows(regimes, reference, candidates)
    out += rows
    out.append("")
    out += summary_lines(pl, reference, candidates, results)
    out.append(regimes_note(hot_path, cold_path, reference))
    if cache_benchmark:
        out.append(cache_benchmark_text(cache_benchmark))
    return "\n".join(out)


def cache_benchmark_text(path):
    """What the cache eviction alone does to the neural initializer, pinned, in one process
    (neural_benchmark's BM_NeuralInitialize/0 and /16384 medians), and the clock's cost."""
    try:
        with open(path) as f:
            runs = json.load(f).get("benchmarks", [])
    except (OSError, ValueError) as e:
        return f"`{path}`: not readable ({e}): the cache's share is not measured.\n"

    def median(name, field="real_time"):
        for b in runs:
            if b.get("run_name") == name and b.get("aggregate_name") == "median":
                return num(b.get(field))
        return NAN
    warm, cold = median("BM_NeuralInitialize/0"), median("BM_NeuralInitialize/16384")
    warm_net = median("BM_NeuralInitialize/0", "inference_us")
    cold_net = median("BM_NeuralInitialize/16384", "inference_us")
    clock = median("BM_SteadyClockNow")
    return (f"Where the gap comes from, measured apart (`{path}`: `taskset -c 1 "
            "build/benchmarks/micro/neural_benchmark --benchmark_filter='BM_NeuralInitialize|"
            "BM_SteadyClockNow|BM_DownsampleDepth' --benchmark_repetitions=5 "
            "--benchmark_enable_random_interleaving=true`, medians): on one pinned core and in "
            f"one process, the whole `neural` initializer takes {fmt(warm, 1)} us warm and "
            f"{fmt(cold, 1)} us after 16 MiB of other data went through the caches (its network "
            f"alone {fmt(warm_net, 1)} -> {fmt(cold_net, 1)} us): the weights and buffers falling "
            "out of cache account for that much of the cold regime's initializer time; the rest "
            "of it comes with the unpinned, parallel runs (the involuntary context switches "
            "above: the solving thread preempted). Page faults are not it (the counts above). "
            f"One reading of the clock costs {fmt(clock, 1)} ns, two per timed interval: not it "
            "either.\n")
