#!/usr/bin/env python3
"""Checks the paper's claims, and this project's own bars, against `warmstart report` JSON.

  scripts/paper_summary.py --planning reports/paper/planning.json
      [--tracking reports/paper/tracking.json] [--solves reports/paper/neural-solves.json]
      [--timing reports/paper/timing.md] [--reference Baseline] [--candidate NEO]
      [-o reports/paper/summary.md]

Inputs are the files `warmstart report DIR --format json --table T` writes (`warmstart.report/1`,
either bare or wrapped as {"T": {...}}). Writes Markdown (stdout without -o):

  * one line per claim: claim | paper | measured here | holds?
    Paper (NEO vs Baseline, 540 flights): -20% L-BFGS iterations, -26% replanning time, the same
    success rate, trajectory cost +1%. Project bars: >= 35% fewer iterations; lower total
    replanning time (inference included: a flight's replanning time is the planner's whole wall
    time, initializer plus optimizer); success not lower than Baseline on any scene by more than
    one flight in twenty.
  * iteration and time changes are the report's paired comparisons of the "all" row
    (`iterations_vs_reference`, `replan_time_vs_reference`: ratio of the means over the flights
    both planners flew, minus one, with a Wilcoxon signed-rank p); a change that meets its bar
    with p >= --alpha is reported as "not shown", not as holding;
  * per-scene success, the paper's own per-scene figures beside them;
  * with --tracking: position and velocity RMSE with and without the foreseeing horizon;
  * with --solves: per-planner means of whatever iteration, time and cost-gap fields the
    solves table carries (read defensively; missing keys are listed, not fatal);
  * with --timing: the machine and the step times recorded by scripts/reproduce-paper.sh.
"""
import argparse
import json
import math
import os
import re
import sys

# The paper's Table "planning_results" (scenes 1-9; Baseline, Geo, NEO).
PAPER_SCENES = ["poles", "forest", "bricks", "random-4", "random-5", "random-6", "random-7",
                "random-8", "random-9"]
PAPER = {
    "Baseline": {
        "success": [0.9, 0.75, 0.6, 0.95, 1.0, 0.9, 0.65, 0.95, 0.95],
        "cost": [39.1, 35.9, 35.6, 38.2, 38.7, 37.9, 37.8, 38.1, 38.2],
        "replan_time_s": [0.179, 0.169, 0.201, 0.137, 0.119, 0.157, 0.191, 0.202, 0.163],
        "iterations": [10.6, 10.1, 9.81, 11.3, 11.5, 11.5, 10.2, 10.2, 9.81],
    },
    "Geo": {
        "success": [0.85, 0.65, 0.7, 1.0, 0.95, 1.0, 0.7, 0.9, 0.75],
        "cost": [37.5, 36.3, 37.5, 36.3, 37.8, 39, 39.6, 37.8, 37.3],
        "replan_time_s": [0.151, 0.168, 0.192, 0.134, 0.136, 0.142, 0.18, 0.184, 0.17],
        "iterations": [11.6, 10, 9.88, 12.6, 12.6, 11.4, 9.94, 10.2, 9.38],
    },
    "NEO": {
        "success": [0.9, 0.8, 0.65, 0.95, 0.9, 0.85, 0.85, 0.8, 0.95],
        "cost": [36.8, 37.2, 37.1, 39, 39.1, 38.2, 37.4, 39, 39],
        "replan_time_s": [0.119, 0.132, 0.143, 0.0923, 0.0893, 0.117, 0.144, 0.171, 0.12],
        "iterations": [8.46, 8.25, 8.12, 9.01, 8.86, 9.29, 8.04, 8.4, 7.55],
    },
}
PAPER_FLIGHTS_PER_CELL = 20
# The paper's Table "tracking_err": (position RMSE m, velocity RMSE m/s), dTf = 0 s and 1 s.
PAPER_TRACKING = {
    "poles": {"without": (0.23, 0.21), "with": (0.13, 0.08)},
    "forest": {"without": (0.28, 0.26), "with": (0.16, 0.12)},
    "bricks": {"without": (0.21, 0.19), "with": (0.10, 0.07)},
}


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def paper_change(metric):
    return mean(PAPER["NEO"][metric]) / mean(PAPER["Baseline"][metric]) - 1


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def pct(x, digits=1):
    return "n/a" if not is_number(x) else f"{100 * x:+.{digits}f}%"


def fmt(x, digits=3):
    if not is_number(x):
        return "-"
    if x != 0 and abs(x) < 10 ** -(digits - 1):
        return f"{x:.{digits}g}"
    return f"{x:.{digits}f}" if abs(x) < 100 else f"{x:.1f}"


def fmt_p(p):
    return "n/a" if not is_number(p) else (f"{p:.3f}" if p >= 0.001 else f"{p:.1e}")


def load_table(path, name, strict=True):
    """The warmstart.report/1 object of table `name` in `path` (bare or wrapped); a different
    "table" name is an error when strict, else a warning."""
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{path}: cannot read a JSON report ({e})")
    if isinstance(data, dict) and "cells" not in data:
        if isinstance(data.get(name), dict):
            data = data[name]
        else:
            tables = [v for v in data.values() if isinstance(v, dict) and "cells" in v]
            if len(tables) == 1:
                data = tables[0]
    if not isinstance(data, dict):
        sys.exit(f"{path}: expected a JSON object (warmstart.report/1), got {type(data).__name__}")
    if data.get("table") not in (None, name):
        message = (f"{path}: a {data.get('table')!r} table, expected {name!r} "
                   f"(`warmstart report DIR --table {name} --format json`)")
        if strict:
            sys.exit(message)
        print("warning: " + message, file=sys.stderr)
    schema = data.get("schema")
    if schema is not None and schema != "warmstart.report/1":
        print(f"warning: {path}: schema {schema!r}, expected 'warmstart.report/1'", file=sys.stderr)
    return data


# ---------------------------------------------------------------------------------------------
# Planning


class Planning:
    def __init__(self, table, path):
        self.path = path
        self.cells = [c for c in table.get("cells", []) if isinstance(c, dict)]
        if not self.cells:
            sys.exit(f"{path}: no planning cells (is it `report --table planning --format json`?)")
        self.reference = table.get("reference")
        self.scenes = table.get("scenes") or []
        if not self.scenes:
            for c in self.cells:
                if c.get("scene") not in self.scenes:
                    self.scenes.append(c.get("scene"))
        self.planners = table.get("planners") or []
        if not self.planners:
            for c in self.cells:
                if c.get("planner") not in self.planners:
                    self.planners.append(c.get("planner"))

    def cell(self, scene, planner):
        for c in self.cells:
            if c.get("scene") == scene and c.get("planner") == planner:
                return c
        return None

    def real_scenes(self):
        return [s for s in self.scenes if s != "all"]


def metric(cell, key, field="mean_successful"):
    if not cell:
        return float("nan")
    v = cell.get(key)
    if isinstance(v, dict):
        v = v.get(field)
    return v if is_number(v) else float("nan")


def paired(cell, key):
    """(relative_change, wilcoxon_p, pairs) of a *_vs_reference comparison, NaN when missing."""
    v = (cell or {}).get(key)
    if not isinstance(v, dict):
        return float("nan"), float("nan"), 0
    rc, p = v.get("relative_change"), v.get("wilcoxon_p")
    return (rc if is_number(rc) else float("nan"), p if is_number(p) else float("nan"),
            v.get("pairs", 0))


def success_of(cell):
    """(successes, flights, rate) of a planning cell."""
    if not cell:
        return 0, 0, float("nan")
    n = cell.get("flights", 0) or 0
    k = cell.get("successes")
    rate = cell.get("success_rate")
    if not is_number(k) and is_number(rate):
        k = round(rate * n)
    if not is_number(rate):
        rate = k / n if n else float("nan")
    return int(k or 0), int(n), rate


def change_verdict(rc, p, bar, alpha, bar_text):
    """Verdict for a change that must be <= bar (bar < 0: a reduction of at least -bar)."""
    if not is_number(rc):
        return "not measured (no paired comparison in the report)"
    if rc > bar:
        return f"**does not hold**: {pct(rc)} (needs {bar_text})"
    if not is_number(p):
        return f"not shown: {pct(rc)} but no p value"
    if p >= alpha:
        return f"not shown: {pct(rc)} meets {bar_text} but p = {fmt_p(p)} >= {alpha}"
    return "holds"


def planning_section(pl, ref, cand, alpha, tolerance, cost_bar):
    out = []
    ref_all, cand_all = pl.cell("all", ref), pl.cell("all", cand)
    if ref_all is None or cand_all is None:
        missing = [name for name, c in ((ref, ref_all), (cand, cand_all)) if c is None]
        sys.exit(f"{pl.path}: no \"all\" row for {', '.join(missing)} "
                 f"(planners in the report: {', '.join(map(str, pl.planners))})")
    if pl.reference and pl.reference != ref:
        print(f"warning: {pl.path}: the report's paired comparisons are against "
              f"{pl.reference!r}, not {ref!r}; rerun `warmstart report --reference {ref}`",
              file=sys.stderr)

    it_rc, it_p, it_pairs = paired(cand_all, "iterations_vs_reference")
    t_rc, t_p, t_pairs = paired(cand_all, "replan_time_vs_reference")
    it_ref, it_cand = metric(ref_all, "iterations"), metric(cand_all, "iterations")
    t_ref, t_cand = metric(ref_all, "replan_time_ms"), metric(cand_all, "replan_time_ms")
    c_ref, c_cand = metric(ref_all, "trajectory_cost"), metric(cand_all, "trajectory_cost")
    cost_rc = c_cand / c_ref - 1 if is_number(c_ref) and c_ref != 0 else float("nan")
    rk, rn, rrate = success_of(ref_all)
    ck, cn, crate = success_of(cand_all)

    def simple_change(a, b):
        return pct(b / a - 1) if is_number(a) and is_number(b) and a != 0 else "n/a"

    it_measured = (f"{pct(it_rc)} (paired over {it_pairs} flights, Wilcoxon p = {fmt_p(it_p)}); "
                   f"means over successful flights {fmt(it_ref, 2)} -> {fmt(it_cand, 2)} "
                   f"({simple_change(it_ref, it_cand)})")
    t_measured = (f"{pct(t_rc)} (paired over {t_pairs} flights, Wilcoxon p = {fmt_p(t_p)}); "
                  f"means over successful flights {fmt(t_ref)} -> {fmt(t_cand)} ms "
                  f"({simple_change(t_ref, t_cand)})")

    # Same success rate: not lower by more than the tolerance (one flight in twenty by default).
    diff = crate - rrate if is_number(crate) and is_number(rrate) else float("nan")
    if not is_number(diff):
        success_verdict = "not measured"
    elif diff < -tolerance - 1e-9:
        success_verdict = (f"**does not hold**: {cand} {100 * diff:+.1f} points below {ref} "
                           f"(tolerance {100 * tolerance:.0f})")
    elif diff > tolerance + 1e-9:
        success_verdict = f"holds ({cand} higher by {100 * diff:.1f} points)"
    else:
        success_verdict = f"holds (difference {100 * diff:+.1f} points)"
    s_ref_lo, s_ref_hi = (ref_all.get("success_wilson95") or [float("nan")] * 2)[:2]
    s_c_lo, s_c_hi = (cand_all.get("success_wilson95") or [float("nan")] * 2)[:2]
    success_measured = (f"{cand} {fmt(crate, 3)} ({ck}/{cn}, Wilson 95% {fmt(s_c_lo, 2)}-"
                        f"{fmt(s_c_hi, 2)}) vs {ref} {fmt(rrate, 3)} ({rk}/{rn}, "
                        f"{fmt(s_ref_lo, 2)}-{fmt(s_ref_hi, 2)})")

    if not is_number(cost_rc):
        cost_verdict = "not measured"
    elif cost_rc <= cost_bar + 1e-12:
        cost_verdict = "holds" + (" (lower cost)" if cost_rc < 0 else "")
    else:
        cost_verdict = f"**does not hold**: {pct(cost_rc)} (paper: at most {pct(cost_bar, 0)})"
    cost_measured = (f"{pct(cost_rc)} (means over successful flights, not paired: "
                     f"{fmt(c_ref, 2)} -> {fmt(c_cand, 2)})")

    # Project bar: per-scene success.
    per_scene_fail, per_scene_missing = [], []
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            per_scene_missing.append(s)
            continue
        _, _, a = success_of(r)
        _, _, b = success_of(c)
        if is_number(a) and is_number(b) and b < a - tolerance - 1e-9:
            per_scene_fail.append(f"{s} ({fmt(b, 2)} vs {fmt(a, 2)})")
    paper_fail = []
    for i, s in enumerate(PAPER_SCENES):
        a, b = PAPER["Baseline"]["success"][i], PAPER["NEO"]["success"][i]
        if b < a - tolerance - 1e-9:
            paper_fail.append(f"{s} ({b:g} vs {a:g})")
    if per_scene_fail:
        scene_verdict = f"**does not hold** on {len(per_scene_fail)} scene(s): " + \
            ", ".join(per_scene_fail)
    elif not pl.real_scenes() or len(per_scene_missing) == len(pl.real_scenes()):
        scene_verdict = "not measured"
    else:
        scene_verdict = "holds"
    if per_scene_missing:
        scene_verdict += " (no cell for " + ", ".join(per_scene_missing) + ")"
    cells_n = sorted({success_of(pl.cell(s, cand))[1] for s in pl.real_scenes()
                      if pl.cell(s, cand)})
    scene_measured = (f"{len(pl.real_scenes()) - len(per_scene_missing)} scenes, "
                      f"{'/'.join(map(str, cells_n)) or '?'} flights per cell; worst "
                      + worst_scene(pl, ref, cand))

    if is_number(t_rc) and t_rc < 0 and is_number(t_p) and t_p < alpha:
        time_bar = "holds"
    elif is_number(t_rc) and t_rc >= 0:
        time_bar = f"**does not hold**: {pct(t_rc)} ({cand} is slower)"
    else:
        time_bar = change_verdict(t_rc, t_p, -1e-12, alpha, "any reduction")

    tol_flights = f"one flight in {round(1 / tolerance)}" if tolerance > 0 else "zero flights"
    rows = [
        ("Paper: fewer L-BFGS iterations than Baseline", f"{pct(paper_change('iterations'), 0)}",
         it_measured, change_verdict(it_rc, it_p, -0.20, alpha, "<= -20%")),
        ("Paper: less replanning time than Baseline", f"{pct(paper_change('replan_time_s'), 0)}",
         t_measured, change_verdict(t_rc, t_p, -0.26, alpha, "<= -26%")),
        ("Paper: same success rate as Baseline",
         f"same ({mean(PAPER['NEO']['success']):.2f} vs {mean(PAPER['Baseline']['success']):.2f})",
         success_measured, success_verdict),
        ("Paper: trajectory cost only slightly higher", f"{pct(paper_change('cost'), 0)}",
         cost_measured, cost_verdict),
        ("Project: >= 35% fewer iterations", f"{pct(paper_change('iterations'), 0)} (misses it)",
         it_measured.split(";")[0], change_verdict(it_rc, it_p, -0.35, alpha, "<= -35%")),
        ("Project: lower total replanning time, inference included",
         f"{pct(paper_change('replan_time_s'), 0)}", t_measured.split(";")[0], time_bar),
        (f"Project: success not below Baseline by more than {tol_flights} on any scene",
         "misses it on " + (", ".join(paper_fail) if paper_fail else "none"),
         scene_measured, scene_verdict),
    ]
    out.append(f"## Claims: {cand} vs {ref}\n")
    out.append("| claim | paper | measured here | holds? |")
    out.append("|---|---|---|---|")
    for r in rows:
        out.append("| " + " | ".join(x.replace("|", "\\|") for x in r) + " |")
    out.append("")
    out.append(f"Source: `{pl.path}`. \"not shown\": the point estimate meets the bar but the "
               f"paired Wilcoxon signed-rank test gives p >= {alpha}. Iterations and replanning "
               "time are paired (same scene, world seed and run seed), over all flights both "
               "planners flew; cost is a mean over successful flights (the paper's definition). "
               "A flight's replanning time is the planner's whole wall time per replan "
               "(initializer, network inference included, plus optimizer), measured on the "
               "machine of the run (see Timing); the paper's times are seconds on its own "
               "ROS/Python stack, so only the relative changes compare.")
    out.append("")
    return "\n".join(out)


def worst_scene(pl, ref, cand):
    worst, worst_diff = None, None
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            continue
        d = success_of(c)[2] - success_of(r)[2]
        if is_number(d) and (worst_diff is None or d < worst_diff):
            worst, worst_diff = s, d
    if worst is None:
        return "n/a"
    return f"{worst} ({100 * worst_diff:+.0f} points)"


def per_scene_section(pl, ref, cand):
    out = [f"## Per scene: {cand} vs {ref}\n",
           "| scene | success " + ref + " | success " + cand + " | paper success " + ref + " / "
           + cand + " | iterations change (p) | replan time change (p) | cost " + ref + " / "
           + cand + " |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    for s in pl.scenes:
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        rk, rn, rr = success_of(r)
        ck, cn, cr = success_of(c)
        if s in PAPER_SCENES and ref in PAPER and cand in PAPER:
            i = PAPER_SCENES.index(s)
            paper = f"{PAPER[ref]['success'][i]:g} / {PAPER[cand]['success'][i]:g}"
        elif s == "all" and ref in PAPER and cand in PAPER:
            paper = f"{mean(PAPER[ref]['success']):.2f} / {mean(PAPER[cand]['success']):.2f}"
        else:
            paper = "-"
        it_rc, it_p, _ = paired(c, "iterations_vs_reference")
        t_rc, t_p, _ = paired(c, "replan_time_vs_reference")
        out.append(f"| {s} | {fmt(rr, 2)} ({rk}/{rn}) | {fmt(cr, 2)} ({ck}/{cn}) | {paper} | "
                   f"{pct(it_rc)} ({fmt_p(it_p)}) | {pct(t_rc)} ({fmt_p(t_p)}) | "
                   f"{fmt(metric(r, 'trajectory_cost'), 1)} / {fmt(metric(c, 'trajectory_cost'), 1)} |")
    out.append("")
    return "\n".join(out)


def planners_section(pl):
    ref = pl.reference or "the reference"
    out = ["## All planners, all scenes\n",
           f"| planner | flights | success | cost | replan time (ms) | iterations | "
           f"iterations vs {ref} (p) | replan time vs {ref} (p) |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for p in pl.planners:
        c = pl.cell("all", p)
        if c is None:
            continue
        k, n, rate = success_of(c)
        it_rc, it_p, _ = paired(c, "iterations_vs_reference")
        t_rc, t_p, _ = paired(c, "replan_time_vs_reference")
        vs_it = "reference" if p == pl.reference else f"{pct(it_rc)} ({fmt_p(it_p)})"
        vs_t = "reference" if p == pl.reference else f"{pct(t_rc)} ({fmt_p(t_p)})"
        out.append(f"| {p} | {n} | {fmt(rate, 2)} | {fmt(metric(c, 'trajectory_cost'), 1)} | "
                   f"{fmt(metric(c, 'replan_time_ms'))} | {fmt(metric(c, 'iterations'), 2)} | "
                   f"{vs_it} | {vs_t} |")
    out.append("\nCost, replanning time and iterations: means over successful flights.\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Tracking


def tracking_section(table, path, without, with_):
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)]
    out = [f"## Tracking: foreseeing horizon ({with_} vs {without})\n"]
    if not cells:
        out.append(f"`{path}` has no tracking cells.\n")
        return "\n".join(out)
    labels = []
    for c in cells:
        if c.get("planner") not in labels:
            labels.append(c.get("planner"))
    if without not in labels or with_ not in labels:
        out.append(f"`{path}` has planners {', '.join(map(str, labels))}; expected "
                   f"{without!r} and {with_!r} (set --tracking-without / --tracking-with).\n")
        return "\n".join(out)
    out.append("| scene | position RMSE (m) without / with | paper | velocity RMSE (m/s) "
               "without / with | paper | late splices without / with | lower with dTf? |")
    out.append("|---|---:|---:|---:|---:|---:|---|")
    scenes = []
    for c in cells:
        if c.get("scene") not in scenes:
            scenes.append(c.get("scene"))
    held, total = 0, 0

    def get(scene, planner):
        for c in cells:
            if c.get("scene") == scene and c.get("planner") == planner:
                return c
        return {}

    for s in scenes:
        a, b = get(s, without), get(s, with_)
        pa, pb = a.get("tracking_rmse_position_m"), b.get("tracking_rmse_position_m")
        va, vb = a.get("tracking_rmse_velocity_mps"), b.get("tracking_rmse_velocity_mps")
        paper = PAPER_TRACKING.get(s)
        pp = f"{paper['without'][0]:g} / {paper['with'][0]:g}" if paper else "-"
        pv = f"{paper['without'][1]:g} / {paper['with'][1]:g}" if paper else "-"
        if all(is_number(x) for x in (pa, pb, va, vb)):
            total += 1
            ok = pb < pa and vb < va
            held += ok
            verdict = "holds" if ok else "**does not hold**" + (
                " (position)" if pb >= pa and vb < va else
                " (velocity)" if vb >= va and pb < pa else "")
        else:
            verdict = "not measured"
        out.append(f"| {s} | {fmt(pa)} / {fmt(pb)} | {pp} | {fmt(va)} / {fmt(vb)} | {pv} | "
                   f"{fmt(a.get('late_splices'), 1)} / {fmt(b.get('late_splices'), 1)} | "
                   f"{verdict} |")
    out.append("")
    out.append(f"Paper claim: with an injected 0.8 s planning delay, the foreseeing horizon "
               f"(dTf = 1 s) lowers both position and velocity tracking RMSE in every scene. "
               f"Measured: lower in {held} of {total} scenes. Means over all flights "
               f"(source `{path}`); no significance test is applied.\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Solves (structure not fixed yet: read defensively)


def flatten(obj, prefix=""):
    """{dotted.key: number} for the numeric leaves of obj (lists of numbers skipped)."""
    flat = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            flat.update(flatten(v, f"{prefix}{k}."))
    elif is_number(obj):
        flat[prefix[:-1]] = float(obj)
    return flat


def find_rows(obj):
    """Dicts in obj that name a planner (keys planner / label / initializer)."""
    rows = []
    if isinstance(obj, dict):
        if any(isinstance(obj.get(k), str) for k in ("planner", "label")):
            rows.append(obj)
        else:
            for v in obj.values():
                rows.extend(find_rows(v))
    elif isinstance(obj, list):
        for v in obj:
            rows.extend(find_rows(v))
    return rows


# Columns of the solves section: (heading, exact keys tried first, fuzzy patterns after). Exact
# keys are those of `warmstart report --table solves --format json` (reports/solves_table.cc);
# dotted keys reach into nested objects (a paired comparison is {relative_change, wilcoxon_p}).
SOLVES_COLUMNS = [
    ("problems", ["problems"], [r"^problems", r"count"]),
    ("accepted", ["accepted"], [r"accept"]),
    ("iterations", ["iterations_mean", "iterations.mean_all", "mean_iterations", "iterations"],
     [r"iterations.*mean", r"mean.*iterations", r"^iterations"]),
    ("total time (ms)", ["total_ms_mean", "total_time_ms.mean_all", "total_time_ms",
                         "mean_total_ms", "total_ms"],
     [r"^total_(wall_)?(time_)?ms", r"total.*(wall|time).*ms", r"total.*ms"]),
    ("initializer time (ms)", ["init_ms_mean", "init_time_ms.mean_all", "init_ms"],
     [r"init.*ms", r"inference.*ms"]),
    ("cost", ["cost_mean", "cost.mean_all", "mean_cost"], [r"^cost(?!_gap).*mean", r"^cost$"]),
    ("cost gap", ["cost_vs_cost_reference.relative_change", "cost_gap.mean_all", "cost_gap"],
     [r"cost_gap", r"gap"]),
    ("iterations vs reference", ["iterations_vs_reference.relative_change"], []),
    ("time vs reference", ["time_vs_reference.relative_change",
                           "total_time_vs_reference.relative_change",
                           "replan_time_vs_reference.relative_change"], [r"time_vs_.*relative"]),
]
SOLVES_EXCLUDE = r"(bootstrap|count_|median|p\d\d|_n$|wilson|pairs|wilcoxon|vs_|relative)"
PERCENT_COLUMNS = {"accepted_share", "cost gap", "iterations vs reference", "time vs reference"}


def pick(keys, exact, patterns, taken):
    for k in exact:
        if k in keys and k not in taken:
            return k
    for pattern in patterns:
        for k in keys:
            if k not in taken and re.search(pattern, k) and not re.search(SOLVES_EXCLUDE, k):
                return k
    return None


def solves_section(path, table):
    out = ["## Solves: the same replanning problems solved by each planner\n"]
    rows = find_rows(table.get("cells", table))
    if not rows:
        keys = ", ".join(sorted(table.keys())) if isinstance(table, dict) else type(table).__name__
        out.append(f"`{path}`: no rows naming a planner found (top-level keys: {keys}).\n")
        return "\n".join(out)
    by_planner = {}
    for r in rows:
        name = r.get("planner") or r.get("label")
        by_planner.setdefault(name, []).append(r)
    # Prefer the pooled row per planner ("all" scene / case) when there is one.
    pooled_key = None
    for key in ("scene", "case", "problem"):
        if any(r.get(key) == "all" for r in rows):
            pooled_key = key
            break
    all_keys = set()
    per_planner = {}
    for name, rs in by_planner.items():
        pooled = [r for r in rs if pooled_key and r.get(pooled_key) == "all"]
        use = pooled or rs
        flats = [flatten(r) for r in use]
        keys = set().union(*flats) if flats else set()
        all_keys |= keys
        per_planner[name] = {
            "rows": len(use), "pooled": bool(pooled),
            "values": {k: mean(f[k] for f in flats if k in f) for k in keys},
        }
    chosen, taken = [], set()
    for label, exact, patterns in SOLVES_COLUMNS:
        key = pick(sorted(all_keys), exact, patterns, taken)
        taken.add(key)
        chosen.append((label, key))
    chosen_present = [(label, key) for label, key in chosen if key]
    reference = table.get("reference") if isinstance(table, dict) else None
    cost_reference = table.get("cost_reference") if isinstance(table, dict) else None

    def heading(label, key):
        if label == "cost gap" and cost_reference:
            label = f"cost gap to {cost_reference}"
        elif label.endswith("vs reference") and reference:
            label = label.replace("reference", reference)
        return label

    out.append("| planner | rows | " + " | ".join(heading(l, k) for l, k in chosen_present) + " |")
    out.append("|---|---:|" + "---:|" * len(chosen_present))
    for name, info in per_planner.items():
        cells = []
        for label, key in chosen_present:
            v = info["values"].get(key)
            if label in PERCENT_COLUMNS:
                text = pct(v)
                p_key = key.rsplit(".", 1)[0] + ".wilcoxon_p" if "." in key else None
                if p_key and is_number(info["values"].get(p_key)):
                    text += f" (p = {fmt_p(info['values'][p_key])})"
                cells.append(text)
            elif label == "accepted" and is_number(v):
                problems = info["values"].get(dict(chosen_present).get("problems"))
                if v == int(v) and is_number(problems) and v <= problems:
                    cells.append(f"{v:.0f}/{problems:.0f}")  # a count
                elif 0 <= v <= 1:
                    cells.append(f"{100 * v:.0f}%")  # a share
                else:
                    cells.append(fmt(v, 3))
            elif label == "problems" and is_number(v):
                cells.append(f"{v:.0f}" if v == int(v) else f"{v:.1f}")
            else:
                cells.append(fmt(v, 3))
        rows_note = "\"all\"" if info["pooled"] else f"{info['rows']} (mean)"
        out.append(f"| {name} | {rows_note} | " + " | ".join(cells) + " |")
    out.append("")
    out.append("Columns from the keys " + ", ".join(f"{label}: `{key}`"
                                                for label, key in chosen_present) + ".")
    missing = [label for label, key in chosen if key is None]
    if missing:
        out.append("Not in the solves report: " + ", ".join(missing) + ".")
    used = {k for _, k in chosen_present}
    used |= {k.rsplit(".", 1)[0] + ".wilcoxon_p" for k in used if "." in k}
    others = sorted(k for k in all_keys if k not in used)
    if others:
        shown = others[:40]
        out.append("Other numeric fields available: " + ", ".join(f"`{k}`" for k in shown)
                   + (f", ... ({len(others) - len(shown)} more)" if len(others) > len(shown)
                      else "") + ".")
    out.append(f"\nSource: `{path}`. Rows: the pooled \"all\" row of each planner where the "
               "report has one, else the unweighted mean of its rows. Changes against "
               f"{reference or 'the reference'} are paired over the problems both solved "
               "(Wilcoxon signed-rank p).\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Timing


def timing_section(path):
    out = ["## Timing\n"]
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        out.append(f"`{path}`: not readable ({e.strerror}).\n")
        return "\n".join(out)
    facts = [line.strip() for line in text.splitlines() if line.strip().startswith("- ")]
    total = None
    for line in text.splitlines():
        m = re.match(r"\|\s*\**total\**\s*\|\s*\**([0-9.]+)", line.strip(), re.I)
        if m:
            total = float(m.group(1))
    out.extend(facts)
    if total is not None:
        out.append(f"- total: {total:.0f} s ({total / 3600:.2f} h)")
    out.append(f"\nStep by step: [`{os.path.basename(path)}`]({os.path.basename(path)}).\n")
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--planning", required=True, help="report --table planning --format json")
    parser.add_argument("--tracking", help="report --table tracking --format json (optional)")
    parser.add_argument("--solves", help="report --table solves --format json (optional)")
    parser.add_argument("--timing", help="timing.md written by scripts/reproduce-paper.sh")
    parser.add_argument("--reference", default="Baseline", help="reference planner label")
    parser.add_argument("--candidate", default="NEO", help="candidate planner label")
    parser.add_argument("--tracking-without", default="NEO dTf=0",
                        help="tracking label without the foreseeing horizon")
    parser.add_argument("--tracking-with", default="NEO dTf=1",
                        help="tracking label with the foreseeing horizon")
    parser.add_argument("--alpha", type=float, default=0.05,
                        help="significance level of the paired Wilcoxon tests (default 0.05)")
    parser.add_argument("--success-tolerance", type=float, default=0.05,
                        help="largest success-rate drop counted as 'not lower' (default 0.05: "
                             "one flight in twenty)")
    parser.add_argument("--cost-bar", type=float, default=0.01,
                        help="largest relative cost increase counted as the paper's claim "
                             "(default 0.01)")
    parser.add_argument("-o", "--output", help="write here instead of stdout")
    args = parser.parse_args()

    pl = Planning(load_table(args.planning, "planning"), args.planning)
    for label in (args.reference, args.candidate):
        if label not in pl.planners:
            sys.exit(f"{args.planning}: no planner {label!r} (planners: "
                     f"{', '.join(map(str, pl.planners))}); set --reference / --candidate")

    parts = ["# Paper claims, measured\n",
             "Generated by `scripts/paper_summary.py` from the `warmstart report` JSON files of "
             "`scripts/reproduce-paper.sh`; do not edit by hand.\n"]
    parts.append(planning_section(pl, args.reference, args.candidate, args.alpha,
                                  args.success_tolerance, args.cost_bar))
    parts.append(per_scene_section(pl, args.reference, args.candidate))
    parts.append(planners_section(pl))
    if args.tracking:
        if os.path.exists(args.tracking):
            parts.append(tracking_section(load_table(args.tracking, "tracking"), args.tracking,
                                          args.tracking_without, args.tracking_with))
        else:
            parts.append(f"## Tracking\n\n`{args.tracking}` not found: not measured.\n")
    if args.solves:
        if os.path.exists(args.solves):
            parts.append(solves_section(args.solves, load_table(args.solves, "solves", strict=False)))
        else:
            parts.append(f"## Solves\n\n`{args.solves}` not found: not measured.\n")
    if args.timing:
        parts.append(timing_section(args.timing))
    text = "\n".join(parts).rstrip() + "\n"
    if args.output:
        os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
