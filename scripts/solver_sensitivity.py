#!/usr/bin/env python3
"""The solver-sensitivity study (issue 28): does NEO's iteration reduction against Baseline
survive a change of solver, and which solver brings Baseline's iterations to the paper's?

  scripts/solver_sensitivity.py OUT_DIR [OUT_DIR ...] [--json PATH] [--md PATH] [--figure PATH]
      [--resamples 2000] [--seed 28]

OUT_DIR: the sweep directory (or its shards) of benchmarks/configs/solver-sensitivity.json, a
"solves" sweep whose planner labels are "<planner>|<solver>" (scripts/solver_variants.py). Without
--json, --md or --figure the Markdown goes to stdout.

Per solver and planner: mean iterations, evaluations and total (wall, CPU) time per problem over
all its problems, the mean iterations per solve (the reference implementation's average_iter_num,
the paper's "Avg. Opt. Iterations": per source flight, the L-BFGS iterations of all its problems
over the solves made, every retry attempt counting as one; then the mean over flights), the
acceptance share, stop-reason counts. Per solver, NEO, Geo and Previous
against Baseline under that same solver: problems pair by source flight (scene, world seed, run
seed), index and fingerprint; the change is the ratio of the paired means minus one over the
pairs both planners' results were accepted in, with a 95% percentile cluster bootstrap interval
that resamples source flights (the problems of one flight are correlated), not problems; a
resample without a ratio (Baseline's sum zero) is left out and counted (bootstrap_dropped). The
verdicts are per solver (NEO's interval against 0 and against the paper's change); the overall
sentences count them, without a multiplicity adjustment.
"""
import argparse
import json
import math
import os
import sys
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from load_runs import read_records  # noqa: E402
from solver_variants import PLANNERS, VARIANTS  # noqa: E402

SCHEMA = "warmstart.solver-sensitivity/1"
# Table "planning_results" of the paper, "Avg. Opt. Iterations" over its nine scenes: NEO's mean
# 8.442 / Baseline's mean 10.559 - 1 (scripts/paper_summary.py's paper_change("iterations"); the
# text rounds it to "20%").
PAPER_NEO_ITERATION_CHANGE = -0.2004
# The same table's Baseline iterations: lowest and highest of the nine scenes' means, as printed
# (9.81 in scenes 3 and 9, 11.5 in scenes 5 and 6); quoted to one decimal, "9.8-11.5".
PAPER_BASELINE_ITERATIONS = (9.81, 11.5)
PAPER_BASELINE_RANGE_TEXT = "9.8-11.5"
# The planning study whose flights this one re-solves, and this study's own config: the coverage
# sentence compares the records' scenes x world seeds with theirs.
ROOT = os.path.join(HERE, "..")
PLANNING_CONFIG = "benchmarks/configs/paper-planning.json"
STUDY_CONFIG = "benchmarks/configs/solver-sensitivity.json"
PER_SOLVE_DEFINITION = (
    "Iterations per solve (the reference implementation's `average_iter_num`, which the paper's "
    "\"Avg. Opt. Iterations\" average over flights) are, per source flight, the L-BFGS iterations "
    "of all its replanning problems divided by the solves made for them (every retry attempt "
    "counts as one solve), then averaged over the flights; iterations per problem (per replan) "
    "are the mean over problems of each problem's kept solve's iterations summed over its "
    "attempts.")

REFERENCE = "Baseline"
CANDIDATES = ["NEO", "Geo", "Previous"]
PLANNER_NAMES = [label for label, _ in PLANNERS]
SOLVERS = [name for name, _, _ in VARIANTS]
DESCRIPTIONS = {name: text for name, text, _ in VARIANTS}
STOP_REASONS = ["gradient", "relative_cost", "max_iterations", "line_search_failed",
                "non_finite", "invalid_input"]
NOTHING_OPTIMIZED = "none"  # stop_reason null
# (key, words): the paired metrics. Cost only over both-accepted pairs.
METRICS = [("iterations", "iterations"), ("evaluations", "cost evaluations"),
           ("total_ms", "total time (wall, ms)"), ("total_cpu_ms", "total time (CPU, ms)"),
           ("cost", "final cost")]
NAN = float("nan")


def finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


# ---- reading -----------------------------------------------------------------------------------

def problem_of(p, where):
    """The fields the study uses of one problem; exits naming `where` on a missing or odd one."""
    if not isinstance(p, dict):
        sys.exit(f"{where}: expected a problem object, got {type(p).__name__}")
    out = {}
    for key in ("iterations", "evaluations", "total_ms", "total_cpu_ms"):
        if not finite(p.get(key)):
            sys.exit(f"{where}: {key!r} is {p.get(key, 'missing')!r}, expected a number")
        out[key] = float(p[key])
    if not isinstance(p.get("accepted"), bool):
        sys.exit(f"{where}: 'accepted' is {p.get('accepted', 'missing')!r}, expected true/false")
    out["accepted"] = p["accepted"]
    if not isinstance(p.get("index"), int) or not isinstance(p.get("fingerprint"), str):
        sys.exit(f"{where}: expected an integer 'index' and a string 'fingerprint'")
    out["index"], out["fingerprint"] = p["index"], p["fingerprint"]
    attempts = p.get("attempts")
    if not isinstance(attempts, int) or isinstance(attempts, bool) or attempts < 0:
        sys.exit(f"{where}: 'attempts' is {p.get('attempts', 'missing')!r}, expected the number "
                 "of solves made (a non-negative integer)")
    out["attempts"] = attempts
    if "stop_reason" not in p:
        sys.exit(f"{where}: no 'stop_reason' (recorded by an older warmstart? re-run the sweep)")
    reason = p["stop_reason"]
    if reason is not None and not isinstance(reason, str):
        sys.exit(f"{where}: 'stop_reason' is {reason!r}, expected a string or null")
    out["stop"] = NOTHING_OPTIMIZED if reason is None else reason
    cost = p["cost"].get("total") if isinstance(p.get("cost"), dict) else None
    if out["accepted"] and not finite(cost):
        sys.exit(f"{where}: an accepted result without a finite 'cost.total' ({cost!r})")
    out["cost"] = float(cost) if finite(cost) else NAN
    out["timed"] = "repeats" in p  # solved under a timing protocol (solves.timing)
    return out


def load(directories):
    """(problems, flights, errors, sweep config or None): one dict per solved problem with its
    solver, planner and source flight; flights: {flight: {scene, world_seed, source_flight,
    problem_counts}}; errors: the runs that threw."""
    problems, flights, errors, runs, config = [], {}, [], {}, None
    for directory in directories:
        path = os.path.join(directory, "runs.jsonl")
        records = read_records([directory])
        if not records:
            sys.exit(f"{path}: no records (has the sweep run?)")
        for record in records:
            key = record.get("key", "?")
            if record.get("schema") != "warmstart.solves/1":
                sys.exit(f"{path}: run {key} is a {record.get('schema')!r} record; expected "
                         "warmstart.solves/1 (the solves sweep of "
                         "benchmarks/configs/solver-sensitivity.json)")
            label = str(record.get("planner"))
            planner, _, solver = label.partition("|")
            if planner not in PLANNER_NAMES or solver not in SOLVERS:
                sys.exit(f"{path}: run {key}: planner label {label!r} is not "
                         f"'<planner>|<solver>' with planner in {', '.join(PLANNER_NAMES)} and "
                         f"solver in {', '.join(SOLVERS)} (scripts/solver_variants.py)")
            if not isinstance(record.get("scene"), str) or "world_seed" not in record:
                sys.exit(f"{path}: run {key}: no 'scene' / 'world_seed'")
            flight = (record["scene"], record["world_seed"], record.get("run_seed"))
            run = (solver, planner, flight)
            if run in runs:
                sys.exit(f"{path}: run {key}: {label} on {flight_name(flight)} is also "
                         f"recorded in {runs[run]}")
            runs[run] = path
            if record.get("failure_reason") == "error":
                errors.append({"file": path, "key": key, "planner": label,
                               "error": str(record.get("error", ""))})
                continue
            info = flights.setdefault(flight, {"scene": flight[0], "world_seed": flight[1],
                                               "source_flight": record.get("source_flight"),
                                               "problem_counts": set()})
            solved = record.get("problems")
            if not isinstance(solved, list):
                sys.exit(f"{path}: run {key}: 'problems' is not a list")
            info["problem_counts"].add(len(solved))
            for i, p in enumerate(solved):
                one = problem_of(p, f"{path}: run {key}: problem {i}")
                one.update(solver=solver, planner=planner, flight=flight)
                problems.append(one)
        if config is None:
            try:
                with open(os.path.join(directory, "sweep.json")) as f:
                    config = json.load(f).get("config")
            except (OSError, ValueError, AttributeError):
                pass
    return problems, flights, errors, config


def flight_name(flight):
    return f"{flight[0]}/{flight[1]}"


# ---- statistics --------------------------------------------------------------------------------

def ratio(a, b):
    return a / b if b else NAN


def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else NAN


def per_solve(ps):
    """Iterations per solve as the reference implementation logs them (average_iter_num =
    iter_num / opt_running_times per flight, both summed over every L-BFGS solve, retries
    included): per source flight, the sum of its problems' iterations over the sum of their
    attempts; then the mean over the flights, overall and per scene. A flight without a solve
    (no attempts) has no value and is left out."""
    sums = {}
    for p in ps:
        s = sums.setdefault(p["flight"], [0.0, 0])
        s[0] += p["iterations"]
        s[1] += p["attempts"]
    values = {f: it / n for f, (it, n) in sums.items() if n > 0}
    scenes = []
    for f in values:
        if f[0] not in scenes:
            scenes.append(f[0])
    return {"mean": mean(values.values()), "flights": len(values),
            "flights_without_solves": len(sums) - len(values),
            "per_scene": {s: mean(v for f, v in values.items() if f[0] == s) for s in scenes}}


def planner_stats(ps):
    n = len(ps)
    out = {"problems": n}
    if not n:
        return out
    for key in ("iterations", "evaluations", "total_ms", "total_cpu_ms"):
        out[key + "_mean"] = sum(p[key] for p in ps) / n
    solve = per_solve(ps)
    out["iterations_per_solve_mean"] = solve["mean"]
    out["iterations_per_solve_flights"] = solve["flights"]
    out["iterations_per_solve_per_scene"] = solve["per_scene"]
    out["attempts_mean"] = sum(p["attempts"] for p in ps) / n
    accepted = [p for p in ps if p["accepted"]]
    out["accepted"] = len(accepted)
    out["acceptance"] = len(accepted) / n
    out["cost_mean_accepted"] = (sum(p["cost"] for p in accepted) / len(accepted)
                                 if accepted else NAN)
    out["stop_reasons"] = stop_counts(ps)
    return out


def stop_counts(ps):
    counts = {r: 0 for r in STOP_REASONS + [NOTHING_OPTIMIZED]}
    for p in ps:
        counts[p["stop"]] = counts.get(p["stop"], 0) + 1
    n = len(ps)
    return {r: {"count": c, "share": c / n if n else NAN} for r, c in counts.items()}


def bootstrap_weights(flights, resamples, seed, name):
    """(resamples x flights) multiplicities: each row draws len(flights) source flights with
    replacement. Seeded by the comparison's name, so adding a solver leaves the others alone."""
    f = len(flights)
    rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
    draws = rng.integers(0, f, size=(resamples, f))
    return (draws[:, :, None] == np.arange(f)).sum(axis=1).astype(float)


def paired_change(pairs, flight_index, weights, key, mask):
    """Ratio of the paired means minus one over the pairs in mask, with its cluster interval."""
    n = int(mask.sum())
    out = {"pairs": n, "planner_mean": NAN, "baseline_mean": NAN, "relative_change": NAN,
           "ci95": [NAN, NAN], "bootstrap_resamples": int(weights.shape[0]),
           "bootstrap_dropped": 0}
    if not n:
        return out
    cand = np.array([c[key] for c, _ in pairs])
    ref = np.array([r[key] for _, r in pairs])
    f = weights.shape[1]
    sc = np.bincount(flight_index[mask], weights=cand[mask], minlength=f)
    sr = np.bincount(flight_index[mask], weights=ref[mask], minlength=f)
    out.update(planner_mean=sc.sum() / n, baseline_mean=sr.sum() / n,
               relative_change=ratio(sc.sum(), sr.sum()) - 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        boot = (weights @ sc) / (weights @ sr) - 1
    # A resample whose Baseline sum is zero has no ratio: it is left out of the percentiles and
    # counted (bootstrap_dropped; the Markdown names comparisons with any).
    kept = np.isfinite(boot)
    out["bootstrap_dropped"] = int((~kept).sum())
    boot = boot[kept]
    if boot.size:
        out["ci95"] = [float(x) for x in np.percentile(boot, [2.5, 97.5])]
    return out


def compare(cand_ps, ref_ps, resamples, seed, name):
    def key(p):
        return (p["flight"], p["index"], p["fingerprint"])
    ref_by = {key(r): r for r in ref_ps}
    pairs = [(c, ref_by[key(c)]) for c in cand_ps if key(c) in ref_by]
    out = {"pairs_all": len(pairs), "unpaired": len(cand_ps) + len(ref_ps) - 2 * len(pairs)}
    if not pairs:
        return out
    flights = sorted({c["flight"] for c, _ in pairs}, key=str)
    index = {f: i for i, f in enumerate(flights)}
    flight_index = np.array([index[c["flight"]] for c, _ in pairs])
    weights = bootstrap_weights(flights, resamples, seed, name)
    both = np.array([c["accepted"] and r["accepted"] for c, r in pairs])
    everything = np.ones(len(pairs), dtype=bool)
    out["flights"] = len(flights)
    for metric, _ in METRICS:
        out[metric] = paired_change(pairs, flight_index, weights, metric, both)
        if metric != "cost":
            out[metric + "_all_pairs"] = paired_change(pairs, flight_index, weights, metric,
                                                       everything)
    # Acceptance share difference (planner - Baseline) over all pairs.
    d = np.array([float(c["accepted"]) - float(r["accepted"]) for c, r in pairs])
    sd = np.bincount(flight_index, weights=d, minlength=len(flights))
    sn = np.bincount(flight_index, minlength=len(flights)).astype(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        boot = (weights @ sd) / (weights @ sn)
    out["acceptance_difference"] = {
        "pairs": len(pairs), "difference": float(sd.sum() / sn.sum()),
        "ci95": [float(x) for x in np.percentile(boot, [2.5, 97.5])]}
    return out


def distance_to(value, interval):
    lo, hi = interval
    return max(0.0, lo - value, value - hi) if finite(value) else NAN


def analyse(problems, flights, errors, config, directories, resamples, seed):
    groups = {}
    for p in problems:
        groups.setdefault((p["solver"], p["planner"]), []).append(p)
    scenes = []
    for f in flights:
        if f[0] not in scenes:
            scenes.append(f[0])
    solvers = []
    for solver in SOLVERS:
        ps = {planner: groups.get((solver, planner), []) for planner in PLANNER_NAMES}
        everyone = [p for planner in PLANNER_NAMES for p in ps[planner]]
        base = ps[REFERENCE]
        entry = {"solver": solver, "description": DESCRIPTIONS[solver],
                 "measured": bool(base) and bool(ps["NEO"]),
                 "planners": {planner: planner_stats(ps[planner]) for planner in PLANNER_NAMES},
                 "vs_baseline": {c: compare(ps[c], base, resamples, seed, f"{solver}|{c}")
                                 for c in CANDIDATES},
                 "stop_reasons": stop_counts(everyone)}
        per_scene = {}
        for scene in scenes:
            its = [p["iterations"] for p in base if p["flight"][0] == scene]
            per_scene[scene] = sum(its) / len(its) if its else NAN
        overall = entry["planners"][REFERENCE].get("iterations_mean", NAN)
        # overall, per_scene, ...: per problem (per replan); per_solve: the paper's definition.
        solve = per_solve(base)
        solve_scenes = {s: solve["per_scene"].get(s, NAN) for s in scenes}
        entry["baseline_iterations"] = {
            "overall": overall, "per_scene": per_scene,
            "distance_to_paper_range": distance_to(overall, PAPER_BASELINE_ITERATIONS),
            "scenes_in_paper_range": sum(1 for v in per_scene.values()
                                         if distance_to(v, PAPER_BASELINE_ITERATIONS) == 0),
            "per_solve": {
                "overall": solve["mean"], "per_scene": solve_scenes, "flights": solve["flights"],
                "distance_to_paper_range": distance_to(solve["mean"], PAPER_BASELINE_ITERATIONS),
                "scenes_in_paper_range": sum(1 for v in solve_scenes.values()
                                             if distance_to(v, PAPER_BASELINE_ITERATIONS) == 0)}}
        entry["line_search_failed_share"] = {
            "all": entry["stop_reasons"]["line_search_failed"]["share"],
            REFERENCE: entry["planners"][REFERENCE].get("stop_reasons", {})
            .get("line_search_failed", {}).get("share", NAN)}
        solvers.append(entry)
    result = {"schema": SCHEMA, "sources": list(directories),
              "settings": {"resamples": resamples, "seed": seed, "confidence": 0.95,
                           "interval": "percentile cluster bootstrap over source flights",
                           "paper_neo_iteration_change": PAPER_NEO_ITERATION_CHANGE,
                           "paper_baseline_iterations_range": list(PAPER_BASELINE_ITERATIONS),
                           "paper_baseline_iterations_range_quoted": PAPER_BASELINE_RANGE_TEXT,
                           "iterations_per_solve_definition": PER_SOLVE_DEFINITION},
              "coverage": coverage(problems, flights, config),
              "errors": errors, "solvers": solvers}
    result["verdicts"] = verdicts(solvers)
    return result


def coverage(problems, flights, config):
    counts = [max(f["problem_counts"]) for f in flights.values()]
    scenes, seeds = [], []
    for f in flights.values():
        if f["scene"] not in scenes:
            scenes.append(f["scene"])
        if f["world_seed"] not in seeds:
            seeds.append(f["world_seed"])
    sources = [f["source_flight"] for f in flights.values() if isinstance(f["source_flight"], dict)]
    config = config if isinstance(config, dict) else {}
    planning, study = read_config(PLANNING_CONFIG), read_config(STUDY_CONFIG)
    retry = (config.get("flight") or {}).get("retry") if isinstance(config.get("flight"),
                                                                     dict) else None
    return {
        "scenes": scenes, "world_seeds": seeds, "flights": len(flights),
        "problems_per_flight": {"min": min(counts, default=0), "max": max(counts, default=0),
                                "mean": sum(counts) / len(counts) if counts else NAN},
        "problem_counts_differ_between_runs": [flight_name(k) for k, f in flights.items()
                                               if len(f["problem_counts"]) > 1],
        "max_problems_per_flight": (config.get("solves") or {}).get("max_problems_per_flight"),
        "source_planners": sorted({str(s.get("planner")) for s in sources}),
        "source_flights_successful": sum(1 for s in sources if s.get("success") is True),
        "retry": retry,
        "source_overrides": ((config.get("solves") or {}).get("source_planner") or {})
        .get("overrides"),
        "timing_protocol": any(p["timed"] for p in problems),
        # The sweep's own scenes x world seeds (sweep.json), this study's config's and the
        # planning study's (None where unreadable).
        "configured": size_of(config) if config else None,
        "study_config": dict(size_of(study), file=STUDY_CONFIG) if study else None,
        "planning_study": dict(size_of(planning), file=PLANNING_CONFIG) if planning else None,
    }


def read_config(relative):
    try:
        with open(os.path.join(ROOT, relative)) as f:
            data = json.load(f)
        return data if isinstance(data, dict) else None
    except (OSError, ValueError):
        return None


def size_of(config):
    """{scenes, world_seeds}: the scene labels and world seeds of a sweep config (scenes as names
    or as {label, scene} objects, as sweep.json expands them)."""
    scenes = [s.get("label") or s.get("scene") if isinstance(s, dict) else s
              for s in config.get("scenes") or []]
    return {"scenes": [str(s) for s in scenes],
            "world_seeds": list(config.get("world_seeds") or [])}


# ---- verdicts ----------------------------------------------------------------------------------

def neo_iterations(entry):
    c = entry["vs_baseline"]["NEO"].get("iterations") or {}
    rc, (lo, hi) = c.get("relative_change", NAN), c.get("ci95", [NAN, NAN])
    return (rc, lo, hi) if c.get("pairs") and finite(lo) and finite(hi) else None


def names(xs):
    return ", ".join(xs) if xs else "none"


def overall(labels, good, bad):
    """holds if every label is `good`, does not hold if any is `bad`, else inconclusive."""
    if labels and all(x == good for x in labels):
        return "holds"
    return "does not hold" if any(x.startswith(bad) for x in labels) else "inconclusive"


def interval_text(c):
    """'-14.6% [-17.1%, -12.2%] (n=...)' of a paired change, or 'not measured'."""
    if not c or not c.get("pairs"):
        return "not measured"
    lo, hi = c["ci95"]
    return f"{pct(c['relative_change'])} [{pct(lo)}, {pct(hi)}] (n={c['pairs']})"


def chance_misses(n, truth):
    """The caveat for n unadjusted 95% intervals: `truth`, what the true change might be."""
    return (f"no multiplicity adjustment: with {n} intervals, about {0.05 * n:.1f} may miss by "
            f"chance even if the true change were {truth} under every solver")


# The solvers the size verdict names on their own: this project's and the reference's.
KEY_SOLVERS = {"default": "this project's solver",
               "reference": "the reference implementation's optimizer preset and retry "
                            "tolerance"}


def solvers_where(labels, test, n):
    """'k of n solvers (a, b)': the solvers whose label passes `test`."""
    hit = [s for s in labels if test(labels[s])]
    return f"{len(hit)} of {n} solvers" + (f" ({names(hit)})" if hit else "")


def sign_verdict(measured, not_measured):
    """Per solver, whether NEO's 95% interval lies below 0; the overall verdict and its
    sentence."""
    n = len(measured)
    sign = {}
    for s, (rc, lo, hi) in measured:
        sign[s] = "fewer" if hi < 0 else ("more" if lo > 0 else "inconclusive")
    verdict = overall(list(sign.values()), "fewer", "more")
    negative = [s for s, (rc, _, _) in measured if rc < 0]
    head = "Sign of NEO's iteration change against Baseline (negative: fewer iterations): "
    if verdict == "holds":
        sentence = (f"{head}**holds under all {n}** measured solvers: NEO's 95% interval "
                    "lies below 0 under each (per solver: the table below).")
    else:
        sentence = (
            f"{head}NEO's 95% interval lies below 0 under "
            f"{solvers_where(sign, lambda x: x == 'fewer', n)}; above 0 (more iterations) under "
            f"{solvers_where(sign, lambda x: x == 'more', n)}; it contains 0 under "
            f"{solvers_where(sign, lambda x: x == 'inconclusive', n)} "
            f"({chance_misses(n, 'negative')}; per solver: the table below).")
    sentence += f" The point estimate is negative under {len(negative)} of {n}.{not_measured}"
    return {"verdict": verdict, "per_solver": sign, "sentence": sentence}


def size_verdict(measured, not_measured):
    """Per solver, whether NEO's 95% interval contains the paper's iteration change; the counts
    and their sentence."""
    paper = PAPER_NEO_ITERATION_CHANGE
    n = len(measured)
    size = {}
    for s, (rc, lo, hi) in measured:
        if hi < paper:
            size[s] = "does not hold (larger reduction)"
        elif lo > paper:
            size[s] = "does not hold (smaller reduction)"
        else:
            size[s] = "holds" if hi < 0 else "inconclusive"
    counts = {"measured": n,
              "holds": sum(1 for x in size.values() if x == "holds"),
              "smaller_reduction": sum(1 for x in size.values() if "smaller" in x),
              "larger_reduction": sum(1 for x in size.values() if "larger" in x),
              "inconclusive": sum(1 for x in size.values() if x == "inconclusive")}
    outside = counts["smaller_reduction"] + counts["larger_reduction"]
    sentence = (
        f"Size: the paper's NEO iteration change of {pct(paper)} (Table planning_results) lies "
        f"inside NEO's 95% interval (which excludes 0) under "
        f"{solvers_where(size, lambda x: x == 'holds', n)}; outside it under {outside} of {n}: "
        f"the interval lies above it (a smaller reduction) under "
        f"{solvers_where(size, lambda x: 'smaller' in x, n)}, below it (a larger reduction) "
        f"under {solvers_where(size, lambda x: 'larger' in x, n)}; it contains both the "
        f"paper's value and 0 under {solvers_where(size, lambda x: x == 'inconclusive', n)} "
        f"({chance_misses(n, pct(paper))}; per solver: the table below).{not_measured}")
    return {"paper_change": paper, "per_solver": size, "counts": counts, "sentence": sentence}


def key_solvers_verdict(by_name, size):
    """NEO's iteration change under the default and the reference solver, each against the
    paper's value."""
    paper = PAPER_NEO_ITERATION_CHANGE
    key, parts = {}, []
    for s in KEY_SOLVERS:
        e = by_name.get(s)
        c = (e["vs_baseline"]["NEO"].get("iterations") if e else None) or {}
        if s not in size:
            key[s] = {"change": None, "size": "not measured"}
            parts.append(f"not measured under {s}")
            continue
        rc, lo, hi = neo_iterations(e)
        inside = lo <= paper <= hi
        key[s] = {"relative_change": rc, "ci95": [lo, hi], "pairs": c["pairs"],
                  "contains_paper": inside, "size": size[s]}
        parts.append(f"{interval_text(c)} under {s} ({KEY_SOLVERS[s]}), whose interval "
                     + ("contains" if inside else "excludes") + f" {pct(paper)}"
                     + ("" if inside else
                        f" (a {'smaller' if lo > paper else 'larger'} reduction)"))
    sentence = ("Default and reference solvers: NEO's iteration change against Baseline is "
                + "; and ".join(parts) + ".")
    return dict(key, sentence=sentence)


def all_pairs_verdict(by_name):
    """The key solvers' iteration change over all pairs beside the accepted pairs only."""
    all_pairs, parts = {}, []
    for s in KEY_SOLVERS:
        vs = (by_name[s]["vs_baseline"]["NEO"] if s in by_name else {})
        accepted, everything = vs.get("iterations"), vs.get("iterations_all_pairs")
        all_pairs[s] = {"accepted_pairs": accepted, "all_pairs": everything}
        parts.append(f"{interval_text(everything)} under {s} (accepted pairs: "
                     f"{interval_text(accepted)})")
    sentence = (
        "The changes above pair only the problems both planners' results were accepted in, which "
        "conditions on the outcome; over all pairs, accepted or not (`<metric>_all_pairs` in "
        "the JSON), NEO's iteration change is " + " and ".join(parts) + ".")
    return dict(all_pairs, sentence=sentence)


def verdicts(solvers):
    """Per solver, whether NEO's 95% interval for its iteration change against Baseline lies
    below 0 (sign) and contains the paper's value (size); the per-solver verdicts are primary,
    the overall sentences count them (no multiplicity adjustment)."""
    measured = [(e["solver"], neo_iterations(e)) for e in solvers if neo_iterations(e)]
    missing = [e["solver"] for e in solvers if not neo_iterations(e)]
    not_measured = f" Not measured: {names(missing)}." if missing else ""
    size = size_verdict(measured, not_measured)
    by_name = {e["solver"]: e for e in solvers}
    closest, closest_sentence = closest_verdict(solvers)
    return {
        "sign": sign_verdict(measured, not_measured),
        "size": size,
        "key_solvers": key_solvers_verdict(by_name, size["per_solver"]),
        "all_pairs": all_pairs_verdict(by_name),
        "closest": dict(closest, paper_range=list(PAPER_BASELINE_ITERATIONS),
                        sentence=closest_sentence),
        "not_measured": missing,
    }


def closest_verdict(solvers):
    """Which solver brings Baseline's iterations per solve (the paper's definition) closest to
    the paper's range; the per-problem (per-replan) ranking alongside."""
    def ranking(metric):
        rows = []
        for e in solvers:
            b = e["baseline_iterations"]
            solve, problem = b["per_solve"]["overall"], b["overall"]
            value = solve if metric == "per_solve" else problem
            if finite(value):
                rows.append({"solver": e["solver"], "value": value,
                             "distance": distance_to(value, PAPER_BASELINE_ITERATIONS),
                             "per_solve": solve, "per_problem": problem})
        return sorted(rows, key=lambda r: r["distance"])

    def tied(rows):
        return [r for r in rows if r["distance"] - rows[0]["distance"] <= 1e-12] if rows else []

    lo, hi = PAPER_BASELINE_ITERATIONS
    ranked, by_problem = ranking("per_solve"), ranking("per_problem")
    closest = {"metric": "iterations_per_solve", "solvers": [], "value": NAN, "distance": NAN,
               "per_problem_value": NAN, "ranking": ranked,
               "per_problem": {"solvers": [r["solver"] for r in tied(by_problem)],
                               "ranking": by_problem}}
    if not ranked:
        return closest, "Baseline's iterations: not measured."
    best = tied(ranked)
    closest.update(solvers=[r["solver"] for r in best], value=best[0]["value"],
                   distance=best[0]["distance"], per_problem_value=best[0]["per_problem"])
    listed = " and ".join(f"{r['solver']} ({num(r['value'])} per solve, "
                          f"{num(r['per_problem'])} per problem)" for r in best)
    if best[0]["distance"] == 0:
        text = (f"Baseline's mean iterations per solve (the paper's definition) fall inside "
                f"the paper's {PAPER_BASELINE_RANGE_TEXT} under {listed}")
    else:
        side = "below" if best[0]["value"] < lo else "above"
        text = (f"Baseline's mean iterations per solve (the paper's definition) come closest "
                f"to the paper's {PAPER_BASELINE_RANGE_TEXT} under {listed}, "
                f"{num(best[0]['distance'])} {side} it")
    text += (f" (Table planning_results: Baseline's lowest and highest scene, {lo:g} and "
             f"{hi:g})")
    default = next((r for r in ranked if r["solver"] == "default"), None)
    if default and default["solver"] not in closest["solvers"]:
        text += (f"; the default solver gives {num(default['per_solve'])} per solve "
                 f"({num(default['per_problem'])} per problem)")
    near = tied(by_problem)
    text += (". Per problem (per replan, every attempt's iterations summed), the closest is "
             + " and ".join(f"{r['solver']} ({num(r['value'])})" for r in near)
             + (", inside the range" if near[0]["distance"] == 0 else
                f", {num(near[0]['distance'])} "
                f"{'below' if near[0]['value'] < lo else 'above'} it")
             + ". A comparison of means, without an interval: the paper's are over the "
             "successful flights of its nine scenes, these over every source flight of the "
             "scenes measured here.")
    return closest, text


# ---- output ------------------------------------------------------------------------------------

def pct(x, digits=1):
    return f"{100 * x:+.{digits}f}%" if finite(x) else "n/a"


def num(x, digits=2):
    return f"{x:.{digits}f}" if finite(x) else "-"


def change_cell(c):
    return interval_text(c) if c and c.get("pairs") else "-"


def baseline_cell(b, scene):
    """Baseline's iterations per solve / per problem, of one scene or (scene None) overall."""
    if scene is None:
        return f"{num(b['per_solve']['overall'])} / {num(b['overall'])}"
    return f"{num(b['per_solve']['per_scene'].get(scene))} / {num(b['per_scene'].get(scene))}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|---" + "|---:" * (len(header) - 1) + "|"]
    lines += ["| " + " | ".join(str(x) for x in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def coverage_sentence(cov):
    ppf = cov["problems_per_flight"]
    per = (f"{ppf['min']}" if ppf["min"] == ppf["max"] else f"{ppf['min']}-{ppf['max']}")
    cap = (f", at most {cov['max_problems_per_flight']} by the config"
           if cov["max_problems_per_flight"] else "")
    retry = cov["retry"]
    retry_text = ("the paper's retry protocol (flight.retry = \"paper\")" if retry == "paper" else
                  f"flight.retry = {json.dumps(retry)}" if retry is not None else
                  "the sweep's flight.retry (no sweep.json beside runs.jsonl to name it)")
    solver_text = ("the default solver" if not cov["source_overrides"] else
                   f"the overrides {json.dumps(cov['source_overrides'])}")
    text = (f"The study covers {cov['flights']} source flights, scenes "
            f"{', '.join(cov['scenes'])} x world seeds {', '.join(map(str, cov['world_seeds']))}, "
            f"with {per} replanning problems per flight{cap}. The problems are the replans of "
            f"{' / '.join(cov['source_planners']) or 'Baseline'} source flights flown with "
            f"{solver_text} under {retry_text}; "
            f"{cov['source_flights_successful']} of {cov['flights']} reached the goal. Every "
            "planner re-solves the same problems under every solver. " + size_sentence(cov))
    if cov["problem_counts_differ_between_runs"]:
        text += (" The runs of flights " + ", ".join(cov["problem_counts_differ_between_runs"])
                 + " recorded different numbers of problems (is the source flight "
                 "deterministic?).")
    if not cov["timing_protocol"]:
        text += (" Times: one solve per problem, no warm-up, beside other runs (sweep --jobs): "
                 "indicative only.")
    return text


def size_sentence(cov):
    """How the records' scenes x world seeds compare with the planning study's and with this
    study's config, in words derived from them."""
    def size(x):
        return f"{len(x['scenes'])} x {len(x['world_seeds'])}"

    def same(a, b):
        return (a is not None and b is not None and sorted(a["scenes"]) == sorted(b["scenes"])
                and sorted(map(str, a["world_seeds"])) == sorted(map(str, b["world_seeds"])))

    here = {"scenes": cov["scenes"], "world_seeds": cov["world_seeds"]}
    planning, study, configured = (cov.get("planning_study"), cov.get("study_config"),
                                   cov.get("configured"))
    text = f"It covers {len(here['scenes'])} scenes x {len(here['world_seeds'])} world seeds"
    if planning:
        text += (f", the whole planning study ({planning['file']})" if same(here, planning) else
                 f" of the planning study's {size(planning)} ({planning['file']})")
    if study and same(here, study):
        text += (f", chosen ({study['file']}) to fit the time budget of "
                 "scripts/reproduce-paper.sh.")
    elif study:
        text += (f". {study['file']} asks for {size(study)}, chosen to fit the time budget of "
                 "scripts/reproduce-paper.sh; ")
        text += (f"this sweep ran a config of {size(configured)} (sweep.json: an older config, "
                 "or scripts/reproduce-paper.sh --quick)." if same(here, configured) else
                 "this sweep ran another config, or is unfinished.")
    else:
        text += "."
    if configured and configured["scenes"] and not same(here, configured):
        text += (f" The sweep's own config (sweep.json) asks for {size(configured)}: runs are "
                 "missing (an unfinished sweep?).")
    return text


def verdict_lines(result, solvers):
    """The title, the coverage, the verdict sentences and the per-solver verdict table."""
    v = result["verdicts"]
    out = ["# Solver sensitivity of the iteration claim (issue 28)\n",
           f"Generated by `scripts/solver_sensitivity.py` from {', '.join(result['sources'])}; "
           "do not edit by hand.\n", coverage_sentence(result["coverage"]) + "\n",
           "## Verdicts\n", "- " + v["sign"]["sentence"], "- " + v["size"]["sentence"],
           "- " + v["key_solvers"]["sentence"], "- " + v["all_pairs"]["sentence"],
           "- " + v["closest"]["sentence"] + "\n"]
    paper = pct(PAPER_NEO_ITERATION_CHANGE)
    out.append(f"Per solver (the primary verdicts; sign: NEO's 95% interval below 0, \"fewer\", "
               f"or above, \"more\"; size: whether it contains the paper's {paper}, which "
               "\"holds\" only where it also excludes 0):\n")
    out.append(table(["solver", "NEO iterations vs Baseline [95% CI]", "sign",
                      f"paper's {paper}"],
                     [[e["solver"], change_cell(e["vs_baseline"]["NEO"].get("iterations")),
                       v["sign"]["per_solver"].get(e["solver"], "not measured"),
                       v["size"]["per_solver"].get(e["solver"], "not measured")]
                      for e in solvers]))
    out.append(PER_SOLVE_DEFINITION + "\n")
    return out


def left_out_lines(result, solvers):
    """What the changes leave out: runs that threw, unpaired problems, dropped resamples."""
    out = []
    if result["errors"]:
        out.append(f"Runs that threw, left out ({len(result['errors'])}): " + "; ".join(
            f"{e['planner']} ({e['key']}): {e['error'][:120]}" for e in result["errors"]) + "\n")
    unpaired = [f"{c}|{e['solver']} {e['vs_baseline'][c]['unpaired']}" for e in solvers
                for c in CANDIDATES if e["vs_baseline"][c]["unpaired"]
                and e["planners"][c]["problems"]]
    if unpaired:
        out.append("Problems without a partner of the same flight, index and fingerprint (vs "
                   "Baseline; a source flight that differed between runs?): "
                   + ", ".join(unpaired) + ".\n")
    dropped = [f"{c}|{e['solver']} {words}{' (all pairs)' if every else ''} "
               f"{x['bootstrap_dropped']} of {x['bootstrap_resamples']}"
               for e in solvers for c in CANDIDATES for metric, words in METRICS
               for every in (False, True)
               for x in [e["vs_baseline"][c].get(metric + ("_all_pairs" if every else ""))]
               if x and x.get("bootstrap_dropped")]
    if dropped:
        out.append("Bootstrap resamples left out of an interval because Baseline's sum in them "
                   "is zero (no ratio): " + ", ".join(dropped) + ".\n")
    return out


def change_tables(solvers):
    """The means per planner, each metric's change against Baseline and the acceptance
    difference."""
    out = ["## Mean iterations per problem / per solve (all problems), acceptance share\n"]
    out.append(table(["solver"] + PLANNER_NAMES, [
        [e["solver"]] + [f"{num(e['planners'][p].get('iterations_mean'))} / "
                         f"{num(e['planners'][p].get('iterations_per_solve_mean'))} "
                         f"({num(e['planners'][p].get('acceptance'))})"
                         if e["planners"][p]["problems"] else "-" for p in PLANNER_NAMES]
        for e in solvers]))
    for metric, words in METRICS:
        base_key = "cost_mean_accepted" if metric == "cost" else metric + "_mean"
        out.append(f"## {words[0].upper() + words[1:]} vs Baseline\n")
        out.append(table(["solver", "Baseline, mean"] + [f"{c} vs Baseline" for c in CANDIDATES],
                         [[e["solver"], num(e["planners"][REFERENCE].get(base_key), 3)]
                          + [change_cell(e["vs_baseline"][c].get(metric)) for c in CANDIDATES]
                          for e in solvers]))
    out.append("## Acceptance vs Baseline (share accepted, difference in points)\n")
    rows = []
    for e in solvers:
        row = [e["solver"], num(e["planners"][REFERENCE].get("acceptance"), 3)]
        for c in CANDIDATES:
            a = e["vs_baseline"][c].get("acceptance_difference")
            row.append("-" if not a else f"{100 * a['difference']:+.1f} [{100 * a['ci95'][0]:+.1f}"
                       f", {100 * a['ci95'][1]:+.1f}] (n={a['pairs']})")
        rows.append(row)
    out.append(table(["solver", "Baseline accepted"] + [f"{c} - Baseline" for c in CANDIDATES],
                     rows))
    return out


def baseline_and_stop_tables(result, solvers):
    """Baseline's iterations per scene against the paper's range, and the stop reasons."""
    scenes = result["coverage"]["scenes"]
    out = [f"## Baseline iterations per solve / per problem, per scene (paper, per solve: "
           f"{PAPER_BASELINE_RANGE_TEXT})\n"]
    out.append(table(["solver"] + scenes + ["all", "distance to the paper's range, per solve / "
                                            "per problem", "scenes in range, per solve / per "
                                            "problem"],
                     [[e["solver"]] + [baseline_cell(e["baseline_iterations"], s) for s in scenes]
                      + [baseline_cell(e["baseline_iterations"], None),
                         f"{num(e['baseline_iterations']['per_solve']['distance_to_paper_range'])}"
                         f" / {num(e['baseline_iterations']['distance_to_paper_range'])}",
                         f"{e['baseline_iterations']['per_solve']['scenes_in_paper_range']} / "
                         f"{e['baseline_iterations']['scenes_in_paper_range']}"]
                      for e in solvers]))
    reasons = STOP_REASONS + [NOTHING_OPTIMIZED]
    reasons += sorted({r for e in solvers for r in e["stop_reasons"] if r not in reasons})
    out.append("## Stop reasons (share of problems, all four planners)\n")
    out.append(table(["solver"] + reasons + ["line_search_failed, Baseline"],
                     [[e["solver"]] + [f"{100 * e['stop_reasons'][r]['share']:.1f}%"
                                       for r in reasons]
                      + [f"{100 * e['line_search_failed_share'][REFERENCE]:.1f}%"]
                      for e in solvers]))
    return out


def method_lines(result, solvers):
    """How the changes and means are computed, and what each solver is."""
    missing = [e["solver"] for e in result["solvers"] if not e["planners"][REFERENCE]["problems"]]
    s = result["settings"]
    return [
        "Changes: per solver, each planner against Baseline under the same solver, over the "
        "problems of the same source flight (same index and fingerprint) that both planners' "
        "results were accepted in: the ratio of the paired means minus one, with a 95% "
        f"percentile cluster bootstrap interval ({s['resamples']} resamples of the source "
        f"flights, seed {s['seed']}), n pairs. Means per planner are over all its problems; "
        "iterations are the kept solve's L-BFGS iterations summed over retry attempts (per "
        "problem; the per-solve figures divide by the attempts, see above); evaluations over "
        "every attempt; total time is initializer plus "
        "optimizer. Baseline's final cost is the mean over its accepted problems. Acceptance: "
        "the planner's share minus Baseline's over all pairs, in points. Stop reasons: the "
        "kept solve's; \"none\": nothing was optimized. The JSON beside this file also has "
        "the changes over all pairs, accepted or not ("
        "`<metric>_all_pairs`)." + (f" Solvers without records: {', '.join(missing)}."
                                    if missing else "") + "\n",
        "Solvers: " + "; ".join(f"**{e['solver']}**: {e['description']}"
                                for e in solvers) + ".\n"]


def markdown(result):
    solvers = [e for e in result["solvers"] if e["planners"][REFERENCE]["problems"]]
    out = (verdict_lines(result, solvers) + left_out_lines(result, solvers)
           + change_tables(solvers) + baseline_and_stop_tables(result, solvers)
           + method_lines(result, solvers))
    return "\n".join(out)


def figure(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    solvers = [e for e in result["solvers"] if e["planners"][REFERENCE]["problems"]]
    x = np.arange(len(solvers))
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.8))
    colors = {"NEO": "tab:blue", "Geo": "tab:orange", "Previous": "tab:green"}
    for k, c in enumerate(CANDIDATES):
        rc, lo, hi = [], [], []
        for e in solvers:
            it = e["vs_baseline"][c].get("iterations") or {}
            ci = it.get("ci95", [NAN, NAN])
            rc.append(100 * it.get("relative_change", NAN))
            lo.append(100 * ci[0])
            hi.append(100 * ci[1])
        rc, lo, hi = map(np.array, (rc, lo, hi))
        ok = np.isfinite(rc) & np.isfinite(lo) & np.isfinite(hi)
        if ok.any():
            left.errorbar((x + (k - 1) * 0.22)[ok], rc[ok], yerr=[(rc - lo)[ok], (hi - rc)[ok]],
                          fmt="o", capsize=3, label=c, color=colors[c])
    left.axhline(0, color="black", lw=0.8)
    left.axhline(100 * PAPER_NEO_ITERATION_CHANGE, color="gray", ls="--", lw=1,
                 label=f"paper, NEO ({pct(PAPER_NEO_ITERATION_CHANGE, 0)})")
    left.set_ylabel("iterations vs Baseline, same solver (%)")
    left.set_title("Iteration change vs Baseline (95% cluster bootstrap)")
    right.axhspan(*PAPER_BASELINE_ITERATIONS, color="tab:olive", alpha=0.25, zorder=2,
                  label=f"paper's Baseline, {PAPER_BASELINE_RANGE_TEXT}")
    right.bar(x, [e["baseline_iterations"]["per_solve"]["overall"] for e in solvers],
              color="tab:gray", alpha=0.7, label="Baseline per solve, all scenes")
    for k, scene in enumerate(result["coverage"]["scenes"]):
        right.plot(x, [e["baseline_iterations"]["per_solve"]["per_scene"].get(scene, NAN)
                       for e in solvers], ".", color="black", alpha=0.6, zorder=3,
                   label="per solve, per scene" if k == 0 else None)
    right.plot(x, [e["baseline_iterations"]["overall"] for e in solvers], "_", color="tab:red",
               markersize=14, mew=2, zorder=4, label="per problem (per replan), all scenes")
    right.set_ylabel("Baseline iterations (per solve: the paper's)")
    right.set_title("Baseline's absolute iterations")
    for ax in (left, right):
        ax.set_xlim(-0.5, len(solvers) - 0.5)
        ax.set_xticks(x)
        ax.set_xticklabels([e["solver"] for e in solvers], rotation=45, ha="right")
        ax.legend(fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plain(x):
    """JSON-ready: NaN as null, tuples as lists."""
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x


def write(path, text):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="+", metavar="OUT_DIR",
                        help="the solver-sensitivity sweep directory (or its shards)")
    parser.add_argument("--json", help="write the numbers here (warmstart.solver-sensitivity/1)")
    parser.add_argument("--md", help="write the Markdown report here")
    parser.add_argument("--figure", help="write the figure here (PNG)")
    parser.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples")
    parser.add_argument("--seed", type=int, default=28, help="bootstrap seed")
    args = parser.parse_args()
    if args.resamples < 1:
        parser.error("--resamples must be positive")
    problems, flights, errors, config = load(args.directories)
    if not problems:
        sys.exit(f"{', '.join(args.directories)}: no solved problems in the records")
    result = analyse(problems, flights, errors, config, args.directories, args.resamples,
                     args.seed)
    text = markdown(result)
    if args.json:
        write(args.json, json.dumps(plain(result), indent=2, allow_nan=False) + "\n")
    if args.md:
        write(args.md, text)
    if args.figure:
        figure(result, args.figure)
    if not (args.json or args.md or args.figure):
        sys.stdout.write(text)
    for name in ("sign", "size", "key_solvers", "all_pairs", "closest"):
        print(result["verdicts"][name]["sentence"].replace("**", ""), file=sys.stderr)


if __name__ == "__main__":
    main()
