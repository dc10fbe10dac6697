#!/usr/bin/env python3
"""Tests scripts/solver_sensitivity.py on synthetic solves records with known numbers: means and
paired changes, stop-reason shares, the per-solver verdicts and the sentences counting them,
the bootstrap resamples dropped for want of a ratio, the all-pairs changes, iterations per solve
(the reference's average_iter_num: per flight, iterations over attempts, then the mean over
flights), that the bootstrap resamples source flights (not problems), and that bad input is an
error naming its file.

  solver_sensitivity_test.py [--source REPO] [--work DIR]
"""
import importlib.util
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_test import check, close, run_checks  # noqa: E402,F401




def problem(index, iterations, accepted=True, stop="relative_cost", cost=40.0, attempts=1):
    return {"index": index, "fingerprint": f"fp{index:02d}", "iterations": iterations,
            "evaluations": 2 * iterations, "total_ms": 0.1 * iterations,
            "total_cpu_ms": 0.09 * iterations, "opt_ms": 0.08 * iterations, "init_ms": 0.01,
            "accepted": accepted, "status": "converged", "attempts": attempts, "stop_reason": stop,
            "cost": {"total": cost}}


def record(label, scene, seed, problems, failure=""):
    planner = label.split("|")[0]
    r = {"schema": "warmstart.solves/1", "key": f"h|{scene}|{seed}|{seed + 100}|{label}",
         "scene": scene, "world_seed": seed, "run_seed": seed + 100, "run_index": 0,
         "planner": label, "initializer": planner.lower(), "success": not failure,
         "failure_reason": failure,
         "source_flight": {"planner": "Baseline", "initializer": "uniform", "success": True}}
    if failure == "error":
        r["error"] = "synthetic failure"
    else:
        r["problems"] = problems
        r["problem_count"] = len(problems)
    return r


def write_sweep(directory, records, torn_tail=False):
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "runs.jsonl"), "w") as f:
        for i, r in enumerate(records):
            f.write(json.dumps(dict(r, sweep_index=i)) + "\n")
        if torn_tail:
            f.write(json.dumps(records[0])[:40])  # a sweep killed mid-append
    with open(os.path.join(directory, "sweep.json"), "w") as f:
        json.dump({"schema": "warmstart.sweep-run/1",
                   "config": {"flight": {"retry": "paper"},
                              "solves": {"max_problems_per_flight": 3}}}, f)


def main_sweep(directory):
    """2 scenes x 2 world seeds, 3 problems a flight, solvers default and tol-1e-2.

    default: Baseline 7 iterations on poles, 9 on forest; NEO 0.7x on poles, 0.9x on forest;
    Geo as Baseline but 12 iterations and not accepted on poles/1 problem 0; Baseline stops on
    line_search_failed on each flight's problem 2. tol-1e-2: Baseline 12, NEO 1.1x, NEO's
    poles/1 problem 0 not optimized (stop_reason null); Previous's only run threw."""
    records = []
    for scene, base in (("poles", 7.0), ("forest", 9.0)):
        factor = 0.7 if scene == "poles" else 0.9
        for seed in (1, 2):
            records.append(record("Baseline|default", scene, seed, [
                problem(i, base, stop="line_search_failed" if i == 2 else "relative_cost")
                for i in range(3)]))
            records.append(record("NEO|default", scene, seed, [
                problem(i, base * factor, stop="gradient", cost=44.0) for i in range(3)]))
            odd = scene == "poles" and seed == 1
            records.append(record("Geo|default", scene, seed, [
                problem(0, 12.0 if odd else base, accepted=not odd)]
                + [problem(i, base) for i in (1, 2)]))
            records.append(record("Baseline|tol-1e-2", scene, seed,
                                  [problem(i, 12.0) for i in range(3)]))
            records.append(record("NEO|tol-1e-2", scene, seed, [
                problem(i, 13.2, stop=None if (odd and i == 0) else "gradient")
                for i in range(3)]))
    records.append(record("Previous|tol-1e-2", "poles", 1, [], failure="error"))
    write_sweep(directory, records, torn_tail=True)


def run(script, *args):
    return subprocess.run([sys.executable, script] + list(args), capture_output=True, text=True)


def analyse(script, work, name, records):
    """Writes `records` as the sweep work/NAME and runs the script on it: returns its JSON result
    and the path of its Markdown, or (None, None) after a failed check when it exits non-zero."""
    sweep = os.path.join(work, name)
    write_sweep(sweep, records)
    path, md = (os.path.join(work, "reports", f"{name}.{k}") for k in ("json", "md"))
    r = run(script, sweep, "--json", path, "--md", md)
    check(r.returncode == 0, f"{name}: exited {r.returncode}: {r.stderr[-1500:]}")
    if r.returncode != 0:
        return None, None
    with open(path) as f:
        return json.load(f), md


def solver(result, name):
    return next(e for e in result["solvers"] if e["solver"] == name)


def check_main(script, work):
    sweep = os.path.join(work, "main")
    main_sweep(sweep)
    out = {k: os.path.join(work, "reports", f"main.{k}") for k in ("json", "md", "png")}
    r = run(script, sweep, "--json", out["json"], "--md", out["md"], "--figure", out["png"])
    check(r.returncode == 0, f"main: exited {r.returncode}: {r.stderr[-1500:]}")
    if r.returncode != 0:
        return
    check("torn final line ignored" in r.stderr, "main: no notice of the torn final line")
    with open(out["json"]) as f:
        result = json.load(f)
    check(result["schema"] == "warmstart.solver-sensitivity/1", "main: schema")
    check([e["solver"] for e in result["solvers"]][:2] == ["default", "reference"],
          "main: solvers not in solver_variants.VARIANTS order")
    d, t = solver(result, "default"), solver(result, "tol-1e-2")
    check(d["planners"]["Baseline"]["problems"] == 12, "main: Baseline|default problems")
    check(close(d["planners"]["Baseline"]["iterations_mean"], 8.0), "main: Baseline mean")
    check(close(d["planners"]["NEO"]["iterations_mean"], (4.9 + 8.1) / 2), "main: NEO mean")
    check(close(d["planners"]["Geo"]["acceptance"], 11 / 12), "main: Geo acceptance")

    neo = d["vs_baseline"]["NEO"]["iterations"]
    # (6 x 4.9 + 6 x 8.1) / (6 x 7 + 6 x 9) - 1 = 13/16 - 1
    check(close(neo["relative_change"], -0.1875), f"main: NEO change {neo['relative_change']}")
    check(neo["pairs"] == 12, "main: NEO pairs")
    lo, hi = neo["ci95"]
    check(-0.3 - 1e-9 <= lo <= -0.1875 <= hi <= -0.1 + 1e-9,
          f"main: NEO interval {neo['ci95']} outside the flights' own changes [-30%, -10%]")
    check(close(d["vs_baseline"]["NEO"]["cost"]["relative_change"], 0.1), "main: NEO cost +10%")
    check(close(d["vs_baseline"]["NEO"]["evaluations"]["relative_change"], -0.1875),
          "main: NEO evaluations change")
    geo = d["vs_baseline"]["Geo"]
    check(geo["iterations"]["pairs"] == 11 and close(geo["iterations"]["relative_change"], 0.0),
          f"main: Geo primary (both accepted) {geo['iterations']}")
    check(close(geo["iterations_all_pairs"]["relative_change"], (12 - 7) / 96),
          f"main: Geo over all pairs {geo['iterations_all_pairs']}")
    check(close(geo["acceptance_difference"]["difference"], -1 / 12), "main: Geo acceptance diff")
    check(d["vs_baseline"]["Previous"]["pairs_all"] == 0, "main: Previous|default has no pairs")

    check(close(d["baseline_iterations"]["per_scene"]["poles"], 7.0) and
          close(d["baseline_iterations"]["per_scene"]["forest"], 9.0), "main: per-scene Baseline")
    check(close(d["baseline_iterations"]["distance_to_paper_range"], 9.81 - 8.0),
          "main: default's distance to 9.81-11.5")
    check(close(d["line_search_failed_share"]["Baseline"], 1 / 3) and
          close(d["line_search_failed_share"]["all"], 4 / 36), "main: line_search_failed shares")
    check(close(t["stop_reasons"]["none"]["share"], 1 / 24) and
          t["stop_reasons"]["none"]["count"] == 1, "main: stop_reason null counted as none")
    check(close(t["line_search_failed_share"]["Baseline"], 0.0), "main: tol-1e-2 line search")

    v = result["verdicts"]
    check(v["sign"]["per_solver"] == {"default": "fewer", "tol-1e-2": "more"},
          f"main: sign per solver {v['sign']['per_solver']}")
    check(v["sign"]["verdict"] == "does not hold", f"main: sign verdict {v['sign']['verdict']}")
    check(v["size"]["per_solver"]["default"] == "holds" and
          "smaller" in v["size"]["per_solver"]["tol-1e-2"], f"main: size {v['size']}")
    check("verdict" not in v["size"] and v["size"]["counts"] == {
        "measured": 2, "holds": 1, "smaller_reduction": 1, "larger_reduction": 0,
        "inconclusive": 0}, f"main: size counts {v['size']}")
    for text in ("lies below 0 under 1 of 2 solvers (default)", "above 0 (more iterations) "
                 "under 1 of 2 solvers (tol-1e-2)", "no multiplicity adjustment: with 2 "
                 "intervals, about 0.1 may miss"):
        check(text in v["sign"]["sentence"], f"main: the sign sentence lacks {text!r}: "
              f"{v['sign']['sentence']}")
    for text in ("-20.0% (Table planning_results) lies inside NEO's 95% interval (which "
                 "excludes 0) under 1 of 2 solvers (default); outside it under 1 of 2",
                 "a smaller reduction) under 1 of 2 solvers (tol-1e-2)",
                 "even if the true change were -20.0% under every solver"):
        check(text in v["size"]["sentence"], f"main: the size sentence lacks {text!r}: "
              f"{v['size']['sentence']}")
    key = v["key_solvers"]
    check(key["default"]["contains_paper"] is True and
          close(key["default"]["relative_change"], -0.1875) and
          key["default"]["ci95"] == neo["ci95"] and key["reference"]["size"] == "not measured",
          f"main: key solvers {key}")
    check(f"-18.8% [{100 * lo:+.1f}%, {100 * hi:+.1f}%] (n=12) under default" in key["sentence"]
          and "whose interval contains -20.0%" in key["sentence"] and
          "not measured under reference" in key["sentence"], f"main: {key['sentence']}")
    check(all(x["bootstrap_dropped"] == 0 and x["bootstrap_resamples"] == 2000
              for e in result["solvers"] for c in e["vs_baseline"].values()
              for x in c.values() if isinstance(x, dict) and "bootstrap_dropped" in x)
          and "bootstrap_dropped" in neo, "main: resamples dropped where none should be")
    check(v["closest"]["solvers"] == ["tol-1e-2"] and close(v["closest"]["value"], 12.0) and
          close(v["closest"]["distance"], 0.5), f"main: closest {v['closest']}")
    check("reference" in v["not_measured"], "main: unmeasured solvers not listed")
    check(len(result["errors"]) == 1 and result["errors"][0]["planner"] == "Previous|tol-1e-2",
          "main: the errored run is not reported")
    cov = result["coverage"]
    check(cov["scenes"] == ["poles", "forest"] and cov["world_seeds"] == [1, 2] and
          cov["flights"] == 4 and cov["problems_per_flight"]["max"] == 3 and
          cov["retry"] == "paper", f"main: coverage {cov}")

    with open(out["md"]) as f:
        md = f.read()
    check(close(d["planners"]["Baseline"]["iterations_per_solve_mean"], 8.0) and
          close(d["baseline_iterations"]["per_solve"]["overall"], 8.0),
          "main: one attempt a problem, so iterations per solve = per problem")
    for text in ("## Verdicts", "Baseline iterations per solve / per problem, per scene",
                 "Stop reasons", "-18.8% [", "flight.retry = \"paper\"", "It covers 2 scenes x "
                 "2 world seeds of the planning study's 9 x 10", "9.8-11.5",
                 "average_iter_num", "| default | -18.8% [", "(n=12) | fewer | holds |",
                 "(n=12) | more | does not hold (smaller reduction) |",
                 "Default and reference solvers:", "conditions on the outcome"):
        check(text in md, f"main: the Markdown lacks {text!r}")
    check("left out of an interval" not in md, "main: the Markdown names dropped resamples")
    check(os.path.getsize(out["png"]) > 1000, "main: no figure")

    again = os.path.join(work, "reports", "again.json")
    run(script, sweep, "--json", again)
    with open(out["json"]) as a, open(again) as b:
        check(a.read() == b.read(), "main: two runs gave different JSON (bootstrap not seeded)")


def check_per_solve(script, work):
    """Iterations per solve, the reference's average_iter_num (iter_num / opt_running_times per
    flight, every retry attempt a solve), averaged over flights; and the closest-solver verdict
    ranks by it, not by iterations per problem.

    default, Baseline: poles/1 has problems of 10 iterations in 1 attempt and 30 in 3 (10 per
    solve; 20 per problem), poles/2 12 and 14 in 1 each (13), forest/1 8 in 2 attempts and one
    not optimized, 0 in 0 (4). Per solve: (10 + 13 + 4) / 3 = 9 (pooling every problem would
    give 74 / 7), poles 11.5, forest 4; per problem 74 / 6, poles 16.5, forest 4.
    tol-1e-2, Baseline: 11 iterations in 2 attempts on every problem: 11 per problem, inside
    9.81-11.5, but 5.5 per solve. So per solve default is the closest (0.81 below), per problem
    tol-1e-2; default's poles, 11.5 per solve, is in the range (inclusive)."""
    flights = {("poles", 1): [(10.0, 1), (30.0, 3)], ("poles", 2): [(12.0, 1), (14.0, 1)],
               ("forest", 1): [(8.0, 2), (0.0, 0)]}
    records = []
    for (scene, seed), ps in flights.items():
        records.append(record("Baseline|default", scene, seed, [
            problem(i, it, attempts=n, stop="relative_cost" if n else None)
            for i, (it, n) in enumerate(ps)]))
        records.append(record("Baseline|tol-1e-2", scene, seed, [
            problem(i, 11.0, attempts=2) for i in range(len(ps))]))
    result, md = analyse(script, work, "per-solve", records)
    if result is None:
        return
    d, t = solver(result, "default"), solver(result, "tol-1e-2")
    base = d["planners"]["Baseline"]
    check(close(base["iterations_mean"], 74 / 6), f"per-solve: per problem {base}")
    check(close(base["iterations_per_solve_mean"], 9.0) and
          base["iterations_per_solve_flights"] == 3, f"per-solve: per solve {base}")
    check(close(base["iterations_per_solve_per_scene"]["poles"], 11.5) and
          close(base["iterations_per_solve_per_scene"]["forest"], 4.0),
          f"per-solve: per scene {base['iterations_per_solve_per_scene']}")
    check(close(base["attempts_mean"], 8 / 6), "per-solve: attempts per problem")
    b = d["baseline_iterations"]
    check(close(b["per_solve"]["overall"], 9.0) and
          close(b["per_solve"]["per_scene"]["poles"], 11.5) and
          close(b["per_scene"]["poles"], 16.5) and close(b["overall"], 74 / 6),
          f"per-solve: baseline_iterations {b}")
    check(close(b["per_solve"]["distance_to_paper_range"], 9.81 - 9.0) and
          b["per_solve"]["scenes_in_paper_range"] == 1 and b["scenes_in_paper_range"] == 0,
          f"per-solve: distance / scenes in range {b['per_solve']}")
    check(close(t["baseline_iterations"]["per_solve"]["overall"], 5.5) and
          close(t["baseline_iterations"]["overall"], 11.0), "per-solve: tol-1e-2's Baseline")
    c = result["verdicts"]["closest"]
    check(c["metric"] == "iterations_per_solve" and c["solvers"] == ["default"] and
          close(c["value"], 9.0) and close(c["distance"], 9.81 - 9.0) and
          close(c["per_problem_value"], 74 / 6), f"per-solve: closest {c}")
    check(c["per_problem"]["solvers"] == ["tol-1e-2"],
          f"per-solve: closest per problem {c['per_problem']}")
    for text in ("default (9.00 per solve, 12.33 per problem), 0.81 below it",
                 "the paper's 9.8-11.5", "Per problem (per replan", "tol-1e-2 (11.00), inside"):
        check(text in c["sentence"], f"per-solve: the closest sentence lacks {text!r}: "
              f"{c['sentence']}")
    with open(md) as f:
        text = f.read()
    for cell in ("| default | 11.50 / 16.50 | 4.00 / 4.00 | 9.00 / 12.33 |",
                 "| tol-1e-2 | 5.50 / 11.00 | 5.50 / 11.00 | 5.50 / 11.00 |",
                 "12.33 / 9.00 (1.00)"):
        check(cell in text, f"per-solve: the Markdown lacks {cell!r}")


def check_clusters(script, work):
    """Two source flights of 5 problems: NEO halves Baseline's iterations on one, matches them on
    the other. A resample of flights can only pool flight A, flight B or both, so the interval's
    ends are the flights' own changes, -50% and 0%; resampling problems would rarely reach them."""
    records = []
    for seed, neo in ((1, 5.0), (2, 10.0)):
        records.append(record("Baseline|default", "poles", seed,
                              [problem(i, 10.0) for i in range(5)]))
        records.append(record("NEO|default", "poles", seed, [problem(i, neo) for i in range(5)]))
    result, _ = analyse(script, work, "clusters", records)
    if result is None:
        return
    neo = solver(result, "default")["vs_baseline"]["NEO"]["iterations"]
    check(close(neo["relative_change"], -0.25), f"clusters: change {neo['relative_change']}")
    check(close(neo["ci95"][0], -0.5) and close(neo["ci95"][1], 0.0),
          f"clusters: interval {neo['ci95']}, expected [-0.5, 0.0]")


def check_dropped(script, work):
    """Flight poles/1: Baseline solves its 2 problems in 0 iterations, NEO in 4; poles/2: 10
    against 8 (both accepted) and 10 against 20 (NEO's not accepted). A resample drawing poles/1
    twice has a Baseline sum of 0: no ratio, dropped and counted. Accepted pairs: 16 / 10 - 1 =
    +60%, its interval [-20%, +60%] (poles/2 alone: 8 / 10 - 1; both: 16 / 10 - 1); all pairs:
    36 / 20 - 1 = +80%."""
    records = [
        record("Baseline|default", "poles", 1, [problem(i, 0.0, attempts=0, stop=None)
                                                for i in range(2)]),
        record("NEO|default", "poles", 1, [problem(i, 4.0) for i in range(2)]),
        record("Baseline|default", "poles", 2, [problem(0, 10.0), problem(1, 10.0)]),
        record("NEO|default", "poles", 2, [problem(0, 8.0), problem(1, 20.0, accepted=False)])]
    result, md = analyse(script, work, "dropped", records)
    if result is None:
        return
    # The resamples that draw poles/1 (flight 0 in sorted order) twice, from the script's own
    # seeded weights.
    spec = importlib.util.spec_from_file_location("solver_sensitivity", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    weights = module.bootstrap_weights([0, 1], 2000, 28, "default|NEO")
    expected = int((weights[:, 0] == 2).sum())
    check(300 < expected < 700, f"dropped: {expected} of 2000 resamples draw poles/1 twice")
    neo = solver(result, "default")["vs_baseline"]["NEO"]
    it, every = neo["iterations"], neo["iterations_all_pairs"]
    check(close(it["relative_change"], 0.6) and it["pairs"] == 3 and
          close(it["ci95"][0], -0.2) and close(it["ci95"][1], 0.6), f"dropped: accepted {it}")
    check(close(every["relative_change"], 0.8) and every["pairs"] == 4, f"dropped: all {every}")
    for name in ("iterations", "iterations_all_pairs", "evaluations", "evaluations_all_pairs"):
        check(neo[name]["bootstrap_dropped"] == expected and
              neo[name]["bootstrap_resamples"] == 2000,
              f"dropped: {name} dropped {neo[name]['bootstrap_dropped']}, expected {expected}")
    check(neo["cost"]["bootstrap_dropped"] == 0, "dropped: cost (Baseline's is 40) dropped some")
    v = result["verdicts"]
    check(v["sign"]["per_solver"] == {"default": "inconclusive"} and
          v["size"]["per_solver"] == {"default": "does not hold (smaller reduction)"},
          f"dropped: verdicts {v['sign']['per_solver']} {v['size']['per_solver']}")
    check(v["key_solvers"]["default"]["contains_paper"] is False and
          "whose interval excludes -20.0% (a smaller reduction)" in v["key_solvers"]["sentence"],
          f"dropped: {v['key_solvers']}")
    a = v["all_pairs"]
    check(close(a["default"]["all_pairs"]["relative_change"], 0.8) and
          close(a["default"]["accepted_pairs"]["relative_change"], 0.6) and
          "+80.0% [" in a["sentence"] and "(n=4) under default (accepted pairs: +60.0% "
          "[-20.0%, +60.0%] (n=3))" in a["sentence"], f"dropped: all pairs {a}")
    with open(md) as f:
        text = f.read()
    for needle in (f"NEO|default iterations {expected} of 2000",
                   f"NEO|default iterations (all pairs) {expected} of 2000", a["sentence"]):
        check(needle in text, f"dropped: the Markdown lacks {needle!r}")
    check("NEO|default final cost" not in text, "dropped: the Markdown names cost's 0 dropped")


def check_unpaired(script, work):
    """A problem whose fingerprint differs from Baseline's at the same index pairs with nothing."""
    other = dict(problem(1, 8.0), fingerprint="different")
    result, md = analyse(script, work, "unpaired", [
        record("Baseline|default", "poles", 1, [problem(0, 10.0), problem(1, 10.0)]),
        record("NEO|default", "poles", 1, [problem(0, 8.0), other])])
    if result is None:
        return
    neo = solver(result, "default")["vs_baseline"]["NEO"]
    check(neo["unpaired"] == 2 and neo["iterations"]["pairs"] == 1 and
          close(neo["iterations"]["relative_change"], -0.2), f"unpaired: {neo}")
    with open(md) as f:
        check("NEO|default 2" in f.read(), "unpaired: the Markdown does not name them")


def check_errors(script, work):
    def expect_error(name, records, needle, directory=None):
        sweep = directory or os.path.join(work, name)
        if records is not None:
            write_sweep(sweep, records)
        r = run(script, sweep, "--json", os.path.join(work, "reports", name + ".json"))
        runs = os.path.join(sweep, "runs.jsonl")
        check(r.returncode != 0 and runs in r.stderr and needle in r.stderr,
              f"{name}: exited {r.returncode}, stderr {r.stderr[-600:]!r}; expected {runs} and "
              f"{needle!r}")

    good = problem(0, 10.0)
    expect_error("missing", None, "cannot open", os.path.join(work, "no-such-sweep"))
    expect_error("empty", [], "no records")
    lacking = dict(good)
    del lacking["iterations"]
    expect_error("no-iterations", [record("Baseline|default", "poles", 1, [lacking])],
                 "'iterations'")
    no_attempts = dict(good)
    del no_attempts["attempts"]
    expect_error("no-attempts", [record("Baseline|default", "poles", 1, [no_attempts])],
                 "'attempts'")
    no_stop = dict(good)
    del no_stop["stop_reason"]
    expect_error("no-stop-reason", [record("Baseline|default", "poles", 1, [no_stop])],
                 "stop_reason")
    expect_error("bad-label", [record("Baseline", "poles", 1, [good])], "'Baseline'")
    expect_error("bad-solver", [record("NEO|tol-1e-9", "poles", 1, [good])], "'NEO|tol-1e-9'")
    flight = dict(record("Baseline|default", "poles", 1, [good]), schema="warmstart.flight/1")
    expect_error("flight-records", [flight], "warmstart.flight/1")
    twice = record("Baseline|default", "poles", 1, [good])
    expect_error("twice", [twice, dict(twice, key="other")], "also recorded")


def main():
    run_checks(__doc__, "solver_sensitivity.py",
               [check_main, check_per_solve, check_clusters, check_dropped, check_unpaired,
                check_errors],
               "solver_sensitivity: means, iterations per solve, paired changes, cluster "
               "intervals, dropped resamples, stop reasons, verdicts and input errors as expected")


if __name__ == "__main__":
    main()
