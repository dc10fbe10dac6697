#!/usr/bin/env python3
"""Checks the paper's claims, and this project's own bars, against `warmstart report` JSON.

  scripts/paper_summary.py --planning reports/paper/planning.json
      [--noretry reports/paper/planning-noretry.json] [--tracking reports/paper/tracking.json]
      [--solves reports/paper/neural-solves.json] [--timing reports/paper/timing.md]
      [--solver-sensitivity reports/paper/solver-sensitivity.json]
      [--calibration reports/paper/calibration.json]
      [--scene-difficulty reports/paper/scene-difficulty.json]
      [--reference Baseline] [--candidate NEO] [--alpha 0.05] [--protocol TEXT]
      [-o reports/paper/summary.md]

Inputs are the files `warmstart report DIR --format json --table T` writes (`warmstart.report/1`,
either bare or wrapped as {"T": {...}}). Writes Markdown (stdout without -o):

  * one line per claim: claim | paper | measured here | holds?
    Paper (NEO vs Baseline, 540 flights): -20% L-BFGS iterations, -26% replanning time, the same
    success rate, trajectory cost +1%. Project bars: >= 35% fewer iterations; lower total
    replanning time (inference included: a flight's replanning time is the planner's whole wall
    time, initializer plus optimizer); success not lower than Baseline on any scene by more than
    one flight in twenty (and whether any drop is significant, McNemar exact with Holm).
  * iteration, replanning-time and cost claims use the report's PRIMARY paired comparisons of
    the "all" row (`<quantity>_vs_reference.completed`: flights both planners completed; ratio
    of the paired means minus one, cluster bootstrap 95% interval, sign-flip permutation p of the
    clusters, with the Wilcoxon signed-rank p as a robustness check); the
    SECONDARY comparison (`.all`: all paired flights, failures included) is shown beside it. A
    change that meets its bar with p >= --alpha is reported as "not shown", not as holding;
  * success claims use McNemar's exact test on the paired outcomes (`success_vs_reference`),
    per scene with the report's Holm adjustment across the scenes;
  * per scene: success of both (Wilson 95%), McNemar p and Holm p, the primary changes of
    iterations, replanning time and cost with their intervals and Holm p; the paper's success;
  * all planners: success, cost, replanning time, iterations (chosen start / all starts),
    evaluations and solves per replan, optimizer us per iteration and per evaluation, means with
    medians beside them;
  * with --noretry (a planning report of the same scenes flown with flight.retry = off): success,
    iterations and the candidate's primary iteration change under each protocol;
  * with --tracking: position and velocity RMSE with and without the foreseeing horizon;
  * with --solves: per planner, the solves report's iterations, evaluations, times per iteration
    and per evaluation, cost gap, and the primary / secondary paired changes;
  * with --solves: the break-even of the time claim (the initializer budget below which the
    candidate's total time would equal the reference's, and the iteration reduction it would
    need at its measured initializer time); with --sizes, the network-size study on validation
    worlds as a table and (--tradeoff-figure) a figure;
  * with --solver-sensitivity (scripts/solver_sensitivity.py --json): whether NEO's iteration
    change keeps its sign and the paper's size under each solver, and which solver brings
    Baseline's iterations closest to the paper's;
  * with --calibration (`warmstart report DIR... --table calibration --format json`): per flight
    profile, how many cells fall inside their band, and per tracking scene (poles: the scene the
    px4-iris knobs were fitted on; forest, bricks: the validation) the position RMSE with the
    foreseeing horizon beside the paper's;
  * with --scene-difficulty (scripts/scene_difficulty.py --out-json): a few sentences on how the
    scenes' geometry compares with the paper's worlds;
  * with --timing: the machine and the step times recorded by scripts/reproduce-paper.sh.

Every table is followed by a paragraph that says which flights are paired, which are means and
which medians, the flight protocol (--protocol) and the trajectory-cost metric (the report's
`metric_description`). A planning report that lacks a key the claims need is an error naming the
file and the key (regenerate it with this version of `warmstart report`); values that are null
(NaN) in the report print as "n/a" or "-".
"""
import argparse
import collections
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

DEFAULT_PROTOCOL = ("retry protocol of the paper's reference planner (flight.retry = paper): "
                    "after a solve whose weighted collision cost exceeds 10, re-solve from the "
                    "uniform guess with waypoints perturbed by N(0, 0.5 m), up to 5 attempts; "
                    "iterations summed over attempts")
NAN = float("nan")


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else NAN


def paper_change(metric_name):
    return mean(PAPER["NEO"][metric_name]) / mean(PAPER["Baseline"][metric_name]) - 1


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def num(v):
    return float(v) if is_number(v) else NAN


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


def md_cell(text):
    return str(text).replace("|", "\\|")


def optional_section(path, title, build):
    """build() when the file `path` exists, else a section `title` saying it was not measured."""
    if os.path.exists(path):
        return build()
    return f"## {title}\n\n`{path}` not found: not measured.\n"


def load_script_json(path, what, schema, producer):
    """A script's JSON output with its schema; exits naming the file and what was expected."""
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{path}: cannot read the {what} JSON ({e})")
    if not isinstance(data, dict) or data.get("schema") != schema:
        sys.exit(f"{path}: expected schema '{schema}' ({producer})")
    return data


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
# Paired comparisons

# One paired comparison: relative change of the paired means, its cluster bootstrap 95%
# interval, the sign-flip permutation p of the clusters (the primary test) and its Holm
# adjustment across scenes (NaN where there is none), the number of pairs, the Wilcoxon p and its
# Holm adjustment (a robustness check that ignores the clusters), the number of clusters, the
# design effect and (cost comparisons) the non-inferiority test's p at the report's margin.
Paired = collections.namedtuple("Paired", "rc lo hi p p_holm pairs w w_holm clusters deff margin_p")
NO_PAIRS = Paired(NAN, NAN, NAN, NAN, NAN, 0, NAN, NAN, 0, NAN, NAN)


def paired_of(v):
    """Paired from one {"pairs", "clusters", "relative_change", "bootstrap95", "permutation_p",
    "wilcoxon_p", "design_effect"[, ..._holm][, "margin_test"]} (reports/number_format.h)."""
    if not isinstance(v, dict):
        return NO_PAIRS
    ci = v.get("bootstrap95")
    lo, hi = (ci[0], ci[1]) if isinstance(ci, list) and len(ci) == 2 else (NAN, NAN)
    pairs, clusters = v.get("pairs"), v.get("clusters")
    margin = v.get("margin_test") if isinstance(v.get("margin_test"), dict) else {}
    return Paired(num(v.get("relative_change")), num(lo), num(hi), num(v.get("permutation_p")),
                  num(v.get("permutation_p_holm")), int(pairs) if is_number(pairs) else 0,
                  num(v.get("wilcoxon_p")), num(v.get("wilcoxon_p_holm")),
                  int(clusters) if is_number(clusters) else 0, num(v.get("design_effect")),
                  num(margin.get("p")))


def paired(cell, key, which="completed"):
    """The comparison `key` of a cell: for the planning report's {"completed": P, "all": P},
    `which` picks PRIMARY ("completed": flights both planners completed) or SECONDARY ("all":
    all paired flights); a flat P (the solves report's) is returned as it is."""
    v = (cell or {}).get(key)
    if isinstance(v, dict) and ("completed" in v or "all" in v):
        v = v.get(which)
    return paired_of(v)


def ci_text(c):
    return f"[{pct(c.lo)}, {pct(c.hi)}]"


def clusters_text(c):
    return f"{c.clusters} clusters, deff {fmt(c.deff, 2)}"


def change_text(c, holm=False):
    """'-27.4% [-33.4%, -21.0%] p=5.0e-05, Holm p=...; Wilcoxon p=... (n=171, 90 clusters, deff
    1.21)' for a table cell: permutation p first, the Wilcoxon robustness check after."""
    if c.pairs == 0:
        return "- (n=0)"
    if c.clusters == 0 and not is_number(c.p):
        # A report from before the clustered statistics: paired bootstrap over the rows.
        return f"{pct(c.rc)} {ci_text(c)} Wilcoxon p={fmt_p(c.w)} (n={c.pairs}; older report, unclustered)"
    text = f"{pct(c.rc)} {ci_text(c)} p={fmt_p(c.p)}"
    if holm:
        text += f", Holm p={fmt_p(c.p_holm)}"
    return text + f"; Wilcoxon p={fmt_p(c.w)} (n={c.pairs}, {clusters_text(c)})"


def success_pairs(cell):
    """(pairs, only_planner, only_reference, mcnemar_p, mcnemar_p_holm) or None."""
    v = (cell or {}).get("success_vs_reference")
    if not isinstance(v, dict):
        return None
    def count(key):
        x = v.get(key)
        return int(x) if is_number(x) else 0
    return (count("pairs"), count("only_planner"), count("only_reference"),
            num(v.get("mcnemar_p")), num(v.get("mcnemar_p_holm")))


def mcnemar_text(cell, holm=False):
    s = success_pairs(cell)
    if s is None:
        return "-"
    pairs, plus, minus, p, p_holm = s
    text = f"+{plus}/-{minus} p={fmt_p(p)}"
    if holm:
        text += f", Holm p={fmt_p(p_holm)}"
    return text + f" (n={pairs})"


# ---------------------------------------------------------------------------------------------
# Planning

METRICS_REQUIRED = ["trajectory_cost", "replan_time_ms", "iterations"]
COMPARISONS_REQUIRED = ["iterations_vs_reference", "replan_time_vs_reference", "cost_vs_reference"]


class Planning:
    def __init__(self, table, path):
        self.path = path
        cells = table.get("cells")
        if not isinstance(cells, list) or not cells:
            sys.exit(f"{path}: no planning cells (key \"cells\"; is it "
                     "`warmstart report DIR --table planning --format json`?)")
        self.cells = [c for c in cells if isinstance(c, dict)]
        self.reference = table.get("reference")
        if not isinstance(self.reference, str) or not self.reference:
            self.missing("the top level", "reference")
        self.scenes = list(table.get("scenes") or [])
        self.planners = list(table.get("planners") or [])
        for c in self.cells:
            for key in ("scene", "planner"):
                if not isinstance(c.get(key), str):
                    self.missing("a cell", key)
            if c["scene"] not in self.scenes:
                self.scenes.append(c["scene"])
            if c["planner"] not in self.planners:
                self.planners.append(c["planner"])
        self.validate()
        self.margins = table.get("margins") if isinstance(table.get("margins"), dict) else {}
        self.metric = table.get("metric")
        self.metric_description = table.get("metric_description")
        if not isinstance(self.metric_description, str) or not self.metric_description:
            print(f"warning: {path}: no \"metric_description\"; the trajectory-cost metric is "
                  "named by \"metric\" only", file=sys.stderr)
            self.metric_description = (f"trajectory cost: metric {self.metric!r}"
                                       if self.metric else "trajectory cost: metric not stated "
                                       "in the report")

    def missing(self, where, key):
        sys.exit(f"{self.path}: {where} has no key \"{key}\" (written by `warmstart report DIR "
                 "--table planning --format json` of this version; an older report? regenerate "
                 "it)")

    def validate(self):
        """Exit naming the file and the key when a key the summary needs is missing."""
        for c in self.cells:
            where = f"cell (scene {c['scene']!r}, planner {c['planner']!r})"
            for key in ("flights", "successes"):
                if not is_number(c.get(key)):
                    self.missing(where, key)
            for key in METRICS_REQUIRED:
                if not isinstance(c.get(key), dict):
                    self.missing(where, key)
                if "mean_successful" not in c[key]:
                    self.missing(where, f"{key}.mean_successful")
            if c["planner"] == self.reference or self.cell(c["scene"], self.reference) is None:
                continue
            s = c.get("success_vs_reference")
            if not isinstance(s, dict):
                self.missing(where, "success_vs_reference")
            for field in ("pairs", "only_planner", "only_reference", "mcnemar_p",
                          "mcnemar_p_holm", "difference", "newcombe90", "equivalent",
                          "design_effect", "clusters"):
                if field not in s:
                    self.missing(where, f"success_vs_reference.{field}")
            for key in COMPARISONS_REQUIRED:
                v = c.get(key)
                if not isinstance(v, dict):
                    self.missing(where, key)
                for which in ("completed", "all"):
                    if not isinstance(v.get(which), dict):
                        self.missing(where, f"{key}.{which}")
                    for field in ("pairs", "clusters", "relative_change", "bootstrap95",
                                  "permutation_p", "permutation_p_holm", "wilcoxon_p",
                                  "wilcoxon_p_holm", "design_effect"):
                        if field not in v[which]:
                            self.missing(where, f"{key}.{which}.{field}")

    def cell(self, scene, planner):
        for c in self.cells:
            if c.get("scene") == scene and c.get("planner") == planner:
                return c
        return None

    def real_scenes(self):
        return [s for s in self.scenes if s != "all"]


def metric(cell, key, field="mean_successful"):
    if not cell:
        return NAN
    v = cell.get(key)
    if isinstance(v, dict):
        v = v.get(field)
    return v if is_number(v) else NAN


def mean_median(cell, key, digits=2, scope="successful"):
    """'20.95 (med 20.47)': mean and median over successful (or all) flights; '-' if absent."""
    m = metric(cell, key, f"mean_{scope}")
    if not is_number(m):
        return "-"
    med = metric(cell, key, f"median_{scope}")
    return fmt(m, digits) + (f" (med {fmt(med, digits)})" if is_number(med) else "")


def success_of(cell):
    """(successes, flights, rate) of a planning cell."""
    if not cell:
        return 0, 0, NAN
    n = int(num(cell.get("flights")) if is_number(cell.get("flights")) else 0)
    k = int(num(cell.get("successes")) if is_number(cell.get("successes")) else 0)
    rate = cell.get("success_rate")
    if not is_number(rate):
        rate = k / n if n else NAN
    return k, n, rate


def success_text(cell, digits=2):
    """'0.90 (18/20) [0.70, 0.97]': rate, count, Wilson 95% interval."""
    if not cell:
        return "-"
    k, n, rate = success_of(cell)
    w = cell.get("success_wilson95")
    lo, hi = (num(w[0]), num(w[1])) if isinstance(w, list) and len(w) == 2 else (NAN, NAN)
    return f"{fmt(rate, digits)} ({k}/{n}) [{fmt(lo, 2)}, {fmt(hi, 2)}]"


# Three-valued verdicts, from intervals (issue 30): a claim is "consistent with the paper" when
# the 95% interval contains the paper's value or lies beyond it in the claimed direction, it
# "contradicts" the paper when the interval excludes the value on the wrong side, and it is
# "inconclusive" otherwise (no interval; or, for a claimed effect, an interval that holds both
# the paper's value and no change at all).
CONSISTENT = "consistent with the paper"
CONTRADICTS = "**contradicts the paper**"
INCONCLUSIVE = "inconclusive"


def has_interval(c):
    return c.pairs > 0 and is_number(c.lo) and is_number(c.hi)


def value_verdict(c, paper_value, effect=True):
    """The interval of a change claimed to be at most `paper_value` (a reduction, or a cost
    'only slightly higher') against the paper's value. `effect`: the claim is that there is a
    change (the paper's value is not 'no change'), so an interval that contains both the paper's
    value and 0 cannot tell them apart."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    ci = ci_text(c)
    if c.lo > paper_value:
        return f"{CONTRADICTS}: the 95% interval {ci} lies above the paper's {pct(paper_value, 0)}"
    if c.hi < paper_value:
        return f"{CONSISTENT}: the 95% interval {ci} lies beyond the paper's {pct(paper_value, 0)}"
    if effect and c.lo <= 0 <= c.hi:
        return (f"{INCONCLUSIVE}: the 95% interval {ci} holds both the paper's "
                f"{pct(paper_value, 0)} and no change")
    return f"{CONSISTENT}: the 95% interval {ci} contains the paper's {pct(paper_value, 0)}"


def bar_verdict(c, bar, bar_text):
    """A project bar: the change must be below `bar` (e.g. -0.35 for 35% fewer). Met when the
    whole 95% interval is below it, missed when the whole interval is above it."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    if c.hi < bar:
        return f"meets the bar: the 95% interval {ci_text(c)} lies below {bar_text}"
    if c.lo > bar:
        return f"**misses the bar**: the 95% interval {ci_text(c)} lies above {bar_text}"
    return f"{INCONCLUSIVE}: the 95% interval {ci_text(c)} straddles {bar_text}"


def success_equivalence(cell):
    """(difference, (lo, hi) Newcombe 90%, equivalent, margin, clusters, design effect) of a
    planning cell's success_vs_reference, or None."""
    v = (cell or {}).get("success_vs_reference")
    if not isinstance(v, dict):
        return None
    ci = v.get("newcombe90")
    lo, hi = (num(ci[0]), num(ci[1])) if isinstance(ci, list) and len(ci) == 2 else (NAN, NAN)
    return (num(v.get("difference")), (lo, hi), bool(v.get("equivalent")),
            num(v.get("margin_points")), v.get("clusters"), num(v.get("design_effect")))


def success_verdict_of(cell):
    """'Same success' by TOST: equivalent within the margin (Newcombe's 90% interval inside it)
    is consistent; an interval wholly outside the margin contradicts; else inconclusive."""
    e = success_equivalence(cell)
    if e is None or not is_number(e[1][0]):
        return f"{INCONCLUSIVE} (no interval)"
    d, (lo, hi), equivalent, margin, _, _ = e
    band = f"+-{100 * margin:.0f} points"
    ci = f"[{100 * lo:+.1f}, {100 * hi:+.1f}] points"
    if equivalent:
        return f"{CONSISTENT}: equivalent within {band} (90% interval {ci}, TOST at 5%)"
    if lo >= margin or hi <= -margin:
        return f"{CONTRADICTS}: the 90% interval {ci} lies outside {band}"
    return (f"{INCONCLUSIVE}: the 90% interval {ci} reaches beyond {band}, so equivalence is not "
            "shown (and no difference is shown either)")


def scene_success(pl, ref, cand, alpha):
    """Per-scene success comparison: lists of scenes higher / lower / equal, and those of them
    significantly so (McNemar exact, Holm-adjusted p < alpha)."""
    out = {"higher": [], "lower": [], "equal": [], "sig_higher": [], "sig_lower": [],
           "missing": [], "no_holm": []}
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            out["missing"].append(s)
            continue
        a, b = success_of(r)[2], success_of(c)[2]
        sp = success_pairs(c)
        p_holm = sp[4] if sp else NAN
        if not is_number(p_holm):
            out["no_holm"].append(s)
        if not (is_number(a) and is_number(b)):
            out["missing"].append(s)
        elif b > a + 1e-12:
            out["higher"].append(s)
            if is_number(p_holm) and p_holm < alpha:
                out["sig_higher"].append(s)
        elif b < a - 1e-12:
            out["lower"].append(s)
            if is_number(p_holm) and p_holm < alpha:
                out["sig_lower"].append(s)
        else:
            out["equal"].append(s)
    return out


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


def sentence(text):
    """'trajectory cost: metric ...' -> 'Trajectory cost: metric ....'"""
    text = text.strip().rstrip(".")
    return text[:1].upper() + text[1:] + "." if text else ""


def definitions(pl, protocol, full=False, pairing=True):
    """The definitions under a planning table: pairing, protocol, cost metric; with full, the
    statistics too (once, under the claims)."""
    text = ("Paired flights share scene, world seed and run seed; primary changes pair the "
            "flights both planners completed (both successful), secondary changes all paired "
            "flights, failures included. " if pairing else "")
    if full:
        text += ("A change is the ratio of the paired means minus one, with a cluster "
                 "bootstrap 95% interval and a paired sign-flip permutation p of the same ratio "
                 "(testing no change): the flights of one scene and world seed, all its run "
                 "seeds, are one cluster, resampled and permuted together; n pairs, clusters and "
                 "the design effect (deff, the variance with clusters as units over the same "
                 "with pairs as units) are given, and the Wilcoxon signed-rank p over the pairs "
                 "is a robustness check that ignores the clusters. Success is compared by "
                 "McNemar's exact test on the paired outcomes (+k/-l: pairs only the planner / "
                 "only the reference completed); Holm p adjusts one planner's tests of one "
                 "quantity across the scenes (the pooled row \"all\" is a single test, without "
                 "Holm). Replanning time: the planner's whole wall time per replan "
                 "(initializer, network inference included, plus optimizer), on the machine of "
                 "the run (see Timing). ")
    return text + f"Protocol: {protocol}. " + sentence(pl.metric_description)


def planning_section(pl, ref, cand, alpha, tolerance, cost_bar, protocol, timing=None,
                     rival=None):
    """The claims table. `timing`: (cold, hot) Paired changes of the candidate's total time per
    problem from the pooled timing regimes, the time claim judged on cold; `rival`: (label,
    Planning of a report against the rival) for the candidate-vs-rival row."""
    out = []
    ref_all, cand_all = pl.cell("all", ref), pl.cell("all", cand)
    if ref_all is None or cand_all is None:
        missing = [name for name, c in ((ref, ref_all), (cand, cand_all)) if c is None]
        sys.exit(f"{pl.path}: no \"all\" row for {', '.join(missing)} "
                 f"(planners in the report: {', '.join(map(str, pl.planners))})")
    if pl.reference != ref:
        sys.exit(f"{pl.path}: the report's paired comparisons are against {pl.reference!r}, "
                 f"not {ref!r}; rerun `warmstart report DIR --table planning --format json "
                 f"--reference {ref}` (or pass --reference {pl.reference})")

    def measured(key, unit, digits):
        """Primary change with interval and p; the secondary beside it; means (medians)."""
        p, s = paired(cand_all, key, "completed"), paired(cand_all, key, "all")
        primary = (f"primary (both completed, {p.pairs} paired flights in {p.clusters} "
                   f"clusters, deff {fmt(p.deff, 2)}): {pct(p.rc)} {ci_text(p)}, permutation "
                   f"p = {fmt_p(p.p)} (Wilcoxon p = {fmt_p(p.w)})")
        secondary = (f"secondary (all {s.pairs} paired flights, failures included): "
                     f"{pct(s.rc)} {ci_text(s)}, p = {fmt_p(s.p)}")
        metric_key = {"iterations_vs_reference": "iterations",
                      "replan_time_vs_reference": "replan_time_ms",
                      "cost_vs_reference": "trajectory_cost"}[key]
        means = (f"mean (median) over successful flights {ref} "
                 f"{mean_median(ref_all, metric_key, digits)} -> {cand} "
                 f"{mean_median(cand_all, metric_key, digits)}{unit}")
        return p, primary, f"{primary}; {secondary}; {means}"

    it, it_primary, it_measured = measured("iterations_vs_reference", "", 2)
    t, t_primary, t_measured = measured("replan_time_vs_reference", " ms", 3)
    cost, cost_primary, cost_measured = measured("cost_vs_reference", "", 2)

    # Success: the rates, McNemar (pairs as independent), the TOST interval (clusters counted).
    sp = success_pairs(cand_all)
    pairs, plus, minus, mc_p, _ = sp if sp else (0, 0, 0, NAN, NAN)
    eq = success_equivalence(cand_all)
    per_scene = scene_success(pl, ref, cand, alpha)
    n_scenes = len(pl.real_scenes()) - len(per_scene["missing"])
    scene_counts = (f"per scene: higher on {len(per_scene['higher'])}, lower on "
                    f"{len(per_scene['lower'])}, equal on {len(per_scene['equal'])} of "
                    f"{n_scenes}; significantly higher on {len(per_scene['sig_higher'])} and "
                    f"significantly lower on {len(per_scene['sig_lower'])} of {n_scenes} scenes "
                    f"(McNemar exact, Holm-adjusted p < {alpha})")
    eq_text = ("" if eq is None else
               f"; difference {100 * eq[0]:+.1f} points, Newcombe 90% [{100 * eq[1][0]:+.1f}, "
               f"{100 * eq[1][1]:+.1f}] over {eq[4]} clusters (deff {fmt(eq[5], 2)})")
    success_measured = (f"{cand} {success_text(cand_all, 3)} vs {ref} "
                        f"{success_text(ref_all, 3)} (rate, flights, Wilson 95%); paired over "
                        f"{pairs} flights: +{plus}/-{minus} discordant pairs, McNemar exact p = "
                        f"{fmt_p(mc_p)}{eq_text}; {scene_counts}")
    margin_points = eq[3] if eq is not None and is_number(eq[3]) else tolerance
    tost_success = success_verdict_of(cand_all)

    cost_margin = pl.margins.get("cost_upper", NAN)
    if not is_number(cost.margin_p):
        tost_cost = f"{INCONCLUSIVE} (no non-inferiority test in the report)"
    elif cost.margin_p < alpha:
        tost_cost = (f"shown: the change is below +{100 * cost_margin:.0f}% (one-sided "
                     f"permutation p = {fmt_p(cost.margin_p)})")
    else:
        tost_cost = (f"{INCONCLUSIVE}: not shown below +{100 * cost_margin:.0f}% (one-sided "
                     f"permutation p = {fmt_p(cost.margin_p)})")

    # Project bar: per-scene success within the tolerance; and whether a drop is significant.
    per_scene_fail = []
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            continue
        a, b = success_of(r)[2], success_of(c)[2]
        if is_number(a) and is_number(b) and b < a - tolerance - 1e-9:
            s_pairs = success_pairs(c)
            holm = s_pairs[4] if s_pairs else NAN
            per_scene_fail.append(f"{s} ({fmt(b, 2)} vs {fmt(a, 2)}, Holm p = {fmt_p(holm)})")
    paper_fail = []
    for i, s in enumerate(PAPER_SCENES):
        a, b = PAPER["Baseline"]["success"][i], PAPER["NEO"]["success"][i]
        if b < a - tolerance - 1e-9:
            paper_fail.append(f"{s} ({b:g} vs {a:g})")
    sig_lower = per_scene["sig_lower"]
    sig_text = (f"significantly lower after Holm on {len(sig_lower)} scene(s): "
                + ", ".join(sig_lower) if sig_lower
                else f"no drop significant after Holm (McNemar exact, p < {alpha})")
    if n_scenes == 0:
        scene_verdict = f"{INCONCLUSIVE} (not measured)"
    elif sig_lower:
        scene_verdict = f"**misses the bar**: {sig_text}"
    elif per_scene_fail:
        scene_verdict = (f"{INCONCLUSIVE}: below by more than the tolerance on "
                         f"{len(per_scene_fail)} scene(s) ({', '.join(per_scene_fail)}); "
                         f"{sig_text}")
    else:
        scene_verdict = f"meets the bar (point estimates); {sig_text}"
    if per_scene["missing"]:
        scene_verdict += " (no cell for " + ", ".join(per_scene["missing"]) + ")"
    if per_scene["no_holm"]:
        scene_verdict += " (no Holm p for " + ", ".join(per_scene["no_holm"]) + ")"
    cells_n = sorted({success_of(pl.cell(s, cand))[1] for s in pl.real_scenes()
                      if pl.cell(s, cand)})
    scene_measured = (f"{n_scenes} scenes, {'/'.join(map(str, cells_n)) or '?'} flights per "
                      f"cell; worst {worst_scene(pl, ref, cand)}; {scene_counts}")

    # The time claim: judged on the cold regime (single shots with a flight's cache state) when
    # the timing study is given, else on the flights' own replanning time.
    time_judged, time_measured, time_source = t, t_measured, "the flights' replanning time"
    if timing is not None:
        cold, hot = timing
        time_judged, time_source = cold, "the cold timing regime"
        time_measured = (f"cold regime (single shots, caches evicted, 3 runs pooled): "
                         f"{change_text(cold)}; hot regime (warm, pinned, median of repeats, 3 "
                         f"runs pooled): {change_text(hot)}; in the flights: {t_primary}")
    rows = [
        ("Paper: fewer L-BFGS iterations than Baseline", f"{pct(paper_change('iterations'), 0)}",
         it_measured, value_verdict(it, paper_change("iterations"))),
        ("Paper: less replanning time than Baseline", f"{pct(paper_change('replan_time_s'), 0)}",
         time_measured, value_verdict(time_judged, paper_change("replan_time_s"))
         + f" (judged on {time_source})"),
        ("Paper: same success rate as Baseline",
         f"same ({mean(PAPER['NEO']['success']):.2f} vs {mean(PAPER['Baseline']['success']):.2f})",
         success_measured, tost_success),
        ("Paper: trajectory cost only slightly higher", f"{pct(paper_change('cost'), 0)}",
         cost_measured, value_verdict(cost, paper_change("cost"), effect=False)),
        (f"Equivalence (TOST): success within +-{100 * margin_points:.0f} points of Baseline",
         "-", success_measured.split("; per scene")[0], tost_success),
        (f"Non-inferiority (TOST): cost at most +{100 * cost_margin:.0f}% above Baseline", "-",
         cost_primary, tost_cost),
    ]
    if rival is not None:
        rival_label, rival_pl = rival
        rc = rival_pl.cell("all", cand)
        ri, rt = paired(rc, "iterations_vs_reference"), paired(rc, "replan_time_vs_reference")
        rows.append((f"Rival: {cand} vs {rival_label} (the previous solution, no inference)", "-",
                     f"iterations {change_text(ri)}; replanning time {change_text(rt)}",
                     "iterations: " + rival_verdict(ri) + "; time: " + rival_verdict(rt)))
    rows += [
        ("Project: >= 35% fewer iterations", f"{pct(paper_change('iterations'), 0)}",
         it_primary, bar_verdict(it, -0.35, "-35%")),
        ("Project: lower total replanning time, inference included",
         f"{pct(paper_change('replan_time_s'), 0)}",
         time_measured if timing is not None else t_primary,
         bar_verdict(time_judged, 0.0, "0%") + f" (judged on {time_source})"),
        (f"Project: success not below Baseline by more than {tolerance * 100:.0f} points on any "
         "scene", "misses it on " + (", ".join(paper_fail) if paper_fail else "none"),
         scene_measured, scene_verdict),
    ]
    out.append(f"## Claims: {cand} vs {ref}\n")
    out.append("| claim | paper | measured here | verdict |")
    out.append("|---|---|---|---|")
    for r in rows:
        out.append("| " + " | ".join(md_cell(x) for x in r) + " |")
    out.append("")
    out.append(
        f"Source: `{pl.path}`, row \"all\" (every scene pooled). Verdicts come from intervals: "
        f"\"{CONSISTENT}\" when the 95% interval contains the paper's value or lies beyond it in "
        f"the claimed direction, \"contradicts\" when it excludes the value on the wrong side, "
        f"\"{INCONCLUSIVE}\" otherwise (for a claimed reduction, also when the interval holds "
        "both the paper's value and no change). The project's own bars are met when the whole "
        "interval is on the right side of the bar, missed when it is wholly on the wrong side. "
        f"Equivalence tests (TOST at {alpha}): success within +-{100 * margin_points:.0f} "
        "points (the difference's Newcombe 90% interval on the pairs over the design effect "
        f"inside the margins), cost at most +{100 * cost_margin:.0f}% (one-sided sign-flip "
        "permutation test of the clusters); the same-success claim is judged by that "
        "equivalence, and a McNemar test that is not significant is not taken as equality. "
        "Iteration, replanning-time and cost claims use the primary change (flights both "
        "planners completed); the secondary change (all paired flights, failures included: a "
        "failed flight's means cover only the replans before it failed) is shown beside it "
        "and judged on nothing. Means and medians are over the successful flights of each "
        "planner (the paper's definition), of each flight's mean per replan; iterations are the "
        "chosen start's L-BFGS iterations, summed over the retry attempts of a replan. The "
        "paper's times are seconds on its own ROS/Python stack, so only the relative changes "
        "compare. " + definitions(pl, protocol, full=True))
    out.append("")
    return "\n".join(out)


def rival_verdict(c):
    """A comparison with a rival that makes no claim of its own: which way the interval lies."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    if c.hi < 0:
        return f"lower ({pct(c.rc)} {ci_text(c)})"
    if c.lo > 0:
        return f"**higher** ({pct(c.rc)} {ci_text(c)})"
    return f"{INCONCLUSIVE} ({pct(c.rc)} {ci_text(c)})"


def per_scene_section(pl, ref, cand, protocol):
    out = [f"## Per scene: {cand} vs {ref}\n",
           f"| scene | success {ref} [Wilson 95%] | success {cand} [Wilson 95%] | paper success "
           f"{ref} / {cand} | success +k/-l, McNemar p (Holm p) | iterations change, primary "
           "[95% CI] p (Holm p) | replanning time change, primary | cost change, primary |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in pl.scenes:
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None and c is None:
            continue
        if s in PAPER_SCENES and ref in PAPER and cand in PAPER:
            i = PAPER_SCENES.index(s)
            paper = f"{PAPER[ref]['success'][i]:g} / {PAPER[cand]['success'][i]:g}"
        elif s == "all" and ref in PAPER and cand in PAPER:
            paper = f"{mean(PAPER[ref]['success']):.2f} / {mean(PAPER[cand]['success']):.2f}"
        else:
            paper = "-"
        holm = s != "all"
        changes = [change_text(paired(c, key, "completed"), holm)
                   for key in COMPARISONS_REQUIRED]
        row = [s, success_text(r), success_text(c), paper, mcnemar_text(c, holm)] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Source: `{pl.path}`. Success: rate (successes/flights) [Wilson 95% interval] over all "
        f"flights of the scene; +k/-l: paired flights only {cand} / only {ref} completed, "
        "McNemar exact p. Changes: primary only (flights both planners completed, n pairs), "
        f"{cand} against {ref}: ratio of the paired means minus one [cluster bootstrap 95% "
        "interval], sign-flip permutation p of the clusters (world seeds), Wilcoxon p as a "
        "robustness check, pairs, clusters and design effect; the secondary changes (all paired flights) are in "
        "the report's own table. Holm p adjusts each quantity's tests across the scenes (the "
        "pooled row \"all\" is a single test, without Holm). "
        + definitions(pl, protocol))
    out.append("")
    return "\n".join(out)


def planners_section(pl, protocol):
    ref = pl.reference
    out = ["## All planners, all scenes\n",
           f"| planner | flights | success [Wilson 95%] | success vs {ref}, McNemar | cost, mean "
           f"(median) | replanning time (ms), mean (median) | iterations vs {ref}, primary | "
           f"replanning time vs {ref}, primary | cost vs {ref}, primary |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for p in pl.planners:
        c = pl.cell("all", p)
        if c is None:
            continue
        n = success_of(c)[1]
        if p == ref:
            vs = ["reference"] * 4
        else:
            vs = [mcnemar_text(c)] + [change_text(paired(c, key, "completed"))
                                      for key in COMPARISONS_REQUIRED]
        row = [p, str(n), success_text(c), vs[0], mean_median(c, "trajectory_cost", 1),
               mean_median(c, "replan_time_ms", 3)] + vs[1:]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Source: `{pl.path}`, row \"all\". Cost and replanning time: mean (median) over "
        "successful flights of each flight's mean per replan. Changes against "
        f"{ref}: primary (flights both completed), [cluster bootstrap 95% CI], permutation p, "
        "Wilcoxon p (robustness), n pairs, clusters, design effect. "
        + definitions(pl, protocol))
    out.append("")
    out.append("### Optimizer work per replan\n")
    out.append("| planner | iterations, chosen start | iterations, all starts | cost evaluations | "
               "solves (retry attempts) | optimizer us / iteration | optimizer us / evaluation |")
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    for p in pl.planners:
        c = pl.cell("all", p)
        if c is None:
            continue
        row = [p] + [mean_median(c, key, 2) for key in (
            "iterations", "total_iterations", "evaluations", "attempts", "opt_us_per_iteration",
            "opt_us_per_evaluation")]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        "Per replan, mean (median) over successful flights of each flight's mean: \"chosen "
        "start\" counts the L-BFGS iterations of the start a planner keeps, \"all starts\" every "
        "start of a multi-start planner (the Expert; the two are equal for single-start "
        "planners), both summed over the retry attempts; cost evaluations likewise over every "
        "start and attempt; solves = optimizations per replan (1 + the retry protocol's "
        "re-solves; a multi-start planner's first solve, over all its starts, counts as one; 0 "
        "for a planner that does not optimize). Optimizer us per iteration / "
        "per evaluation: a flight's optimizer time over its iterations (all starts) / "
        "evaluations. \"-\": not in the report. Nothing in this table is paired. "
        + definitions(pl, protocol, pairing=False))
    out.append("")
    return "\n".join(out)


def protocol_section(pl, nr, ref, cand, protocol):
    """Retry on (pl) vs retry off (nr): success, iterations and the primary iteration change."""
    out = ["## Protocol: retry on vs off\n"]
    planners = [p for p in pl.planners if p in nr.planners]
    notes = []
    if nr.reference != pl.reference:
        notes.append(f"the retry-off report compares against {nr.reference!r}, the retry-on "
                     f"report against {pl.reference!r}")
    if sorted(nr.real_scenes()) != sorted(pl.real_scenes()):
        notes.append("the scenes differ: retry on " + ", ".join(pl.real_scenes())
                     + "; retry off " + ", ".join(nr.real_scenes()))
    if nr.metric_description != pl.metric_description:
        notes.append(f"the cost metrics differ (retry off: {nr.metric_description})")
    if not planners:
        out.append(f"`{nr.path}` shares no planner with `{pl.path}` (planners: "
                   f"{', '.join(map(str, nr.planners))}).\n")
        return "\n".join(out)
    vs_ref = pl.reference
    out.append(f"| planner | success, retry on | success, retry off | iterations, retry on | "
               f"iterations, retry off | solves per replan, on / off | iterations vs {vs_ref}, "
               f"primary, retry on | iterations vs {vs_ref}, primary, retry off | success vs "
               f"{vs_ref}, McNemar, on / off |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for p in planners:
        on, off = pl.cell("all", p), nr.cell("all", p)
        if p == pl.reference:
            changes = ["reference", "reference", "reference"]
        else:
            changes = [change_text(paired(on, "iterations_vs_reference", "completed")),
                       change_text(paired(off, "iterations_vs_reference", "completed")),
                       f"{mcnemar_text(on)} / {mcnemar_text(off)}"]
        row = [p, success_text(on), success_text(off), mean_median(on, "iterations"),
               mean_median(off, "iterations"),
               f"{fmt(metric(on, 'attempts'), 2)} / {fmt(metric(off, 'attempts'), 2)}"] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    summary = ""
    if cand in planners and ref in planners:
        a = paired(pl.cell("all", cand), "iterations_vs_reference", "completed")
        b = paired(nr.cell("all", cand), "iterations_vs_reference", "completed")
        summary = (f"{cand}'s primary iteration change against {ref}: {pct(a.rc)} {ci_text(a)} "
                   f"(p = {fmt_p(a.p)}) with retries, {pct(b.rc)} {ci_text(b)} "
                   f"(p = {fmt_p(b.p)}) without. ")
    out.append(
        f"Sources: retry on `{pl.path}` ({protocol}); retry off `{nr.path}` (flight.retry = off: "
        "one solve per replan from the planner's own initial guess(es), no re-solve), the same "
        "scenes and seeds. Row \"all\" (every scene pooled). " + summary
        + "Success: rate (successes/flights) [Wilson 95%]. Iterations: the chosen start's "
        "L-BFGS iterations per replan (summed over attempts under retry), mean (median) over "
        "successful flights; solves per replan: mean over successful flights. Within each "
        f"protocol the change against {vs_ref} is primary (flights both planners completed, "
        "[cluster bootstrap 95% CI], permutation p, Wilcoxon p, n pairs, clusters) and McNemar "
        "compares paired outcomes (+k/-l); across "
        "the protocols nothing is paired or tested. " + sentence(pl.metric_description)
        + (" Note: " + "; ".join(notes) + "." if notes else ""))
    out.append("")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Tracking


def tracking_section(table, path, without, with_, protocol):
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
               f"Measured: lower in {held} of {total} scenes. RMSE: each flight's root mean "
               f"square of desired minus actual position / velocity (every 0.1 s); the table "
               f"gives means over all flights of a scene and label (the tracking report has no "
               f"medians), failed flights included; flights are not paired and no significance "
               f"test is applied; late splices: replans spliced in late, count per flight, "
               f"mean. Protocol: {protocol}. Source `{path}`.\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Solves (`warmstart report DIR --table solves --format json`, reports/solves_table.cc)


def solves_section(path, table, protocol):
    out = ["## Solves: the same replanning problems solved by each planner\n"]
    cells = [c for c in (table.get("cells") or []) if isinstance(c, dict)]
    cells = [c for c in cells if isinstance(c.get("planner"), str)]
    if not cells:
        keys = ", ".join(sorted(table.keys()))
        out.append(f"`{path}`: no cells naming a planner (top-level keys: {keys}).\n")
        return "\n".join(out)
    reference = table.get("reference") or "the reference"
    cost_reference = table.get("cost_reference") or "the cost reference"
    scenes = []
    for c in cells:
        if c.get("scene") not in scenes:
            scenes.append(c.get("scene"))
    # The pooled "all" row where the report has one (it writes one for more than one scene).
    if "all" in scenes:
        rows, show_scene = [c for c in cells if c.get("scene") == "all"], False
    else:
        rows, show_scene = cells, len(scenes) > 1

    def get(c, key):
        return num(c.get(key))

    def count(c, key):
        v = c.get(key)
        return f"{v:.0f}" if is_number(v) else "-"

    lead = "| scene " if show_scene else ""
    lead_rule = "|---" if show_scene else ""
    out.append(lead + "| planner | problems | accepted | iterations, mean (median) | "
               "iterations, all starts | evaluations | evaluations / iteration | solves | "
               "total (ms) | initializer (ms) | optimizer (ms) | optimizer us / iteration | "
               f"optimizer us / evaluation | cost | cost vs {cost_reference} |")
    out.append(lead_rule + "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
               "---:|---:|")
    for c in rows:
        it_mean, it_med = get(c, "iterations_mean"), get(c, "iterations_median")
        evals, total_it = get(c, "evaluations_mean"), get(c, "total_iterations_mean")
        per_it = evals / total_it if is_number(evals) and is_number(total_it) and total_it else NAN
        problems, accepted = c.get("problems"), c.get("accepted")
        accepted_text = (f"{accepted:.0f}/{problems:.0f}" if is_number(accepted)
                         and is_number(problems) else count(c, "accepted"))
        iterations = fmt(it_mean, 2) + (f" ({fmt(it_med, 1)})" if is_number(it_med) else "")
        cost_vs = ("reference" if c.get("planner") == table.get("cost_reference")
                   else change_text(paired(c, "cost_vs_cost_reference")))
        row = ([c.get("scene")] if show_scene else []) + [
            c["planner"], count(c, "problems"), accepted_text, iterations, fmt(total_it, 2),
            fmt(evals, 2), fmt(per_it, 2), fmt(get(c, "attempts_mean"), 2),
            fmt(get(c, "total_ms_mean")), fmt(get(c, "init_ms_mean")), fmt(get(c, "opt_ms_mean")),
            fmt(get(c, "opt_us_per_iteration"), 2), fmt(get(c, "opt_us_per_evaluation"), 2),
            fmt(get(c, "cost_mean"), 2), cost_vs]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Source: `{path}`" + (", the pooled row \"all\" of each planner" if "all" in scenes
                              else "") + ". Per replanning problem, means over all problems "
        "(iterations also the median): iterations are the chosen start's L-BFGS iterations "
        "summed over retry attempts, \"all starts\" every start and attempt; evaluations: cost "
        "evaluations over every start and attempt; evaluations / iteration = mean evaluations "
        "/ mean iterations (all starts); solves: optimizations per problem (retry attempts). "
        "Times are wall-clock (total = initializer + optimizer); optimizer us per iteration / "
        "per evaluation: all optimizer time over all iterations (all starts) / evaluations. "
        "Cost: the optimizer's final cost (a planner that does not optimize: its guess's cost), "
        f"compared with {cost_reference} paired over all problems both solved (accepted or "
        f"not; [95% CI], permutation p, Wilcoxon p, n pairs, clusters). Protocol: {protocol} "
        "(the summary's --protocol; "
        "the solves report does not record it). \"-\": not in the report, or no pairs.")
    first_search = []
    for c in rows:
        g, t = num(c.get("initial_gradient_norm_median")), num(
            c.get("first_line_search_evaluations_mean"))
        if is_number(g) or is_number(t):
            first_search.append(f"{c['planner']} {fmt(g, 3)} / {fmt(t, 2)}")
    if first_search:
        out.append("")
        out.append("Where the optimizer starts, per planner: median gradient norm at the guess / "
                   "mean trial points (cost evaluations) of the first line search, of the kept "
                   "solve (`initial_gradient_norm_median`, `first_line_search_evaluations_mean` "
                   "in the JSON): " + "; ".join(first_search) + ".")
    out.append("")
    out.append(lead + f"| planner | iterations vs {reference}, primary | secondary | total time "
               f"vs {reference}, primary | secondary | optimizer time vs {reference}, primary | "
               "secondary |")
    out.append(lead_rule + "|---|---:|---:|---:|---:|---:|---:|")
    for c in rows:
        if c.get("planner") == table.get("reference"):
            changes = ["reference"] * 6
        else:
            changes = []
            for key in ("iterations_vs_reference", "time_vs_reference", "opt_time_vs_reference"):
                changes += [change_text(paired(c, key)), change_text(paired(c, key + "_all"))]
        row = ([c.get("scene")] if show_scene else []) + [c["planner"]] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Changes against {reference} are paired over the same replanning problems (solved "
        "from the same observation): the ratio of the paired means minus one, with the problems "
        "of one source flight as one cluster: cluster bootstrap 95% interval, sign-flip "
        "permutation p of the clusters, Wilcoxon signed-rank p over the problems as a "
        "robustness check, n pairs, clusters, design effect. Primary: the problems both planners "
        "solved acceptably; secondary: all problems. No multiple-test adjustment. Protocol: "
        f"{protocol}.\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Timing


def seeds_section(path, table, card_path, validation_path="models/seeds/validation.json"):
    """The held-out spread over the training seeds' models (benchmarks/configs/
    neural-seeds-test.json): each NEO-seedK planner's primary iteration change against the
    reference on the test problems, their mean and range, and which one is shipped."""
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)]
    rows = {}
    for c in cells:
        label = str(c.get("planner", ""))
        if label.startswith("NEO-seed") and c.get("scene") in ("all", "poles"):
            rows.setdefault(label, c)
    out = ["## Held-out spread over training seeds\n"]
    if not rows:
        out.append(f"`{path}` has no NEO-seedK planners: not measured.\n")
        return "\n".join(out)
    shipped = None
    try:
        with open(card_path) as f:
            shipped = json.load(f).get("train_config", {}).get("seed")
    except (OSError, ValueError):
        pass
    out.append("| model | training seed | iterations vs reference (primary) | total time vs "
               "reference (primary) | iterations (mean) | accepted | shipped |")
    out.append("|---|---:|---:|---:|---:|---:|---|")
    changes = []
    for label in sorted(rows):
        c = rows[label]
        seed = label[len("NEO-seed"):]
        it = paired(c, "iterations_vs_reference")
        tm = paired(c, "time_vs_reference")
        changes.append(it.rc)
        problems = c.get("problems") or 0
        accepted = c.get("accepted")
        share = f"{accepted}/{problems}" if is_number(accepted) else "-"
        mark = "yes" if shipped is not None and str(shipped) == seed else ""
        out.append(f"| {label} | {seed} | {change_text(it)} | {change_text(tm)} | "
                   f"{fmt(num(c.get('iterations_mean')), 2)} | {share} | {mark} |")
    finite = [x for x in changes if is_number(x)]
    if finite:
        out.insert(1, f"**Headline: the mean over the {len(finite)} training seeds, "
                      f"{pct(mean(finite))} iterations against the reference (range "
                      f"{pct(min(finite))} to {pct(max(finite))})**, not the shipped model's "
                      "own number, because the shipped model was not chosen blind (below).\n")
    validation = validation_ranking(validation_path)
    out.append("")
    out.append(f"Source: `{path}`. The same held-out test problems (poles world seeds 1-20 and "
               "201-220, at most 5 replanning problems of each expert flight) solved by the "
               "model of each training seed; changes are paired against the reference over the "
               "problems both solved acceptably (primary), with cluster (source flight) "
               "bootstrap 95% intervals, permutation p and Wilcoxon p. How the shipped model was "
               "chosen, told truthfully: the rule is the median iteration change on the "
               "validation worlds (181-188, `models/seeds/validation.md`), but the re-selection "
               "under world generator 2 was made after test results for all three seeds had "
               "been committed, so it was not blind to these test problems. "
               + (f"On validation the seeds rank {validation}; a median-of-three rule decided by "
                  "a gap that small picks noise, which is why the headline is the mean over the "
                  "seeds." if validation else "") + "\n")
    return "\n".join(out)


def validation_ranking(path):
    """'seed1 -24.1%, seed3 -23.9%, seed2 -18.3% (a 0.2-point gap between the two best)' from
    the seeds' validation solves report, or '' when it cannot be read."""
    try:
        table = load_table(path, "solves", strict=False)
    except SystemExit:
        return ""
    changes = []
    for c in table.get("cells", []):
        label = str(c.get("planner", "")) if isinstance(c, dict) else ""
        if label.startswith("NEO-seed"):
            rc = paired(c, "iterations_vs_reference").rc
            if is_number(rc):
                changes.append((rc, label[len("NEO-"):]))
    if len(changes) < 2:
        return ""
    changes.sort()
    text = ", ".join(f"{label} {pct(rc)}" for rc, label in changes)
    gap = 100 * abs(changes[1][0] - changes[0][0])
    return f"{text} (a {gap:.1f}-point gap between the two best)"


def solver_sensitivity_section(path):
    """The verdicts of scripts/solver_sensitivity.py (warmstart.solver-sensitivity/1): whether
    NEO's iteration change against Baseline keeps its sign and the paper's size under every
    solver, and which solver brings Baseline's iterations closest to the paper's."""
    data = load_script_json(path, "solver-sensitivity", "warmstart.solver-sensitivity/1",
                            "scripts/solver_sensitivity.py --json")
    verdicts = data.get("verdicts") or {}
    out = ["## Solver sensitivity of the iteration claim\n"]
    # Per solver (the table below) first; the sentences count them (no multiplicity
    # adjustment), then name default and reference and the changes over all pairs (an older
    # JSON has neither of the last two).
    out += [f"- {verdicts[k]['sentence']}" for k in ("sign", "size", "key_solvers", "all_pairs")
            if isinstance(verdicts.get(k), dict) and verdicts[k].get("sentence")]
    closest = verdicts.get("closest") if isinstance(verdicts.get("closest"), dict) else {}
    if closest.get("sentence"):
        # Quotes the closest solver's Baseline iterations per solve (the reference's
        # average_iter_num, the paper's "Avg. Opt. Iterations") and per problem; an older JSON
        # ranked per problem only.
        sentence = closest["sentence"]
        if closest.get("metric") != "iterations_per_solve":
            sentence += (" (This JSON ranks iterations per problem, not per solve as the paper "
                         "counts them: re-run scripts/solver_sensitivity.py.)")
        out.append(f"- {sentence}")
    out.append("")
    out.append("| solver | NEO iterations vs Baseline [95% CI] | sign | paper's size | Baseline "
               "iterations per solve | Baseline iterations per problem |")
    out.append("|---|---:|---|---|---:|---:|")
    sign = (verdicts.get("sign") or {}).get("per_solver") or {}
    size = (verdicts.get("size") or {}).get("per_solver") or {}
    for entry in data.get("solvers") or []:
        name = entry.get("solver")
        it = ((entry.get("vs_baseline") or {}).get("NEO") or {}).get("iterations") or {}
        if not it.get("pairs"):
            continue
        lo, hi = (it.get("ci95") or [None, None])[:2]
        change = f"{pct(it.get('relative_change'))} [{pct(lo)}, {pct(hi)}] (n={it['pairs']})"
        base = entry.get("baseline_iterations") or {}
        solve = fmt((base.get("per_solve") or {}).get("overall"), 2)
        out.append(f"| {md_cell(name)} | {change} | {sign.get(name, '-')} | "
                   f"{size.get(name, '-')} | {solve} | {fmt(base.get('overall'), 2)} |")
    out.append("")
    out.append(f"Source: `{path}` ([`{os.path.splitext(os.path.basename(path))[0]}.md`]"
               f"({os.path.splitext(os.path.basename(path))[0]}.md) has every metric and "
               "planner): the replanning problems of Baseline source flights re-solved by each "
               "planner under each solver of `scripts/solver_variants.py`; changes are paired "
               "over the problems both planners' results were accepted in, with 95% cluster "
               "bootstrap intervals over the source flights. Iterations per solve: per source "
               "flight, the L-BFGS iterations over the solves made (every retry attempt one), "
               "averaged over flights, as the reference implementation's `average_iter_num` "
               "behind the paper's \"Avg. Opt. Iterations\"; per problem: per replan, summed "
               "over its attempts.\n")
    return "\n".join(out)


def solves_cell(table, planner):
    """The pooled ("all") or only scene's cell of a planner in a solves report, or None."""
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)
             and c.get("planner") == planner]
    pooled = [c for c in cells if c.get("scene") == "all"]
    return (pooled or cells or [None])[0]


def share(x, digits=1):
    """A fraction as an unsigned percentage (a reduction, a share)."""
    return f"{100 * x:.{digits}f}%" if is_number(x) else "n/a"


def break_even(ref, cand):
    """Per replanning problem, from means over all problems: what the candidate's initializer
    may cost for its total time to equal the reference's, and the iteration reduction it would
    need at its measured initializer cost. Returns a dict of floats (NaN where undefined)."""
    ref_total, ref_iters = num(ref.get("total_ms_mean")), num(ref.get("total_iterations_mean"))
    ref_us_it = num(ref.get("opt_us_per_iteration"))
    init, opt = num(cand.get("init_ms_mean")), num(cand.get("opt_ms_mean"))
    cand_us_it = num(cand.get("opt_us_per_iteration"))
    cand_iters = num(cand.get("total_iterations_mean"))
    out = {"ref_total_ms": ref_total, "init_ms": init, "opt_ms": opt,
           "budget_ms": ref_total - opt, "ref_us_per_iteration": ref_us_it,
           "cand_us_per_iteration": cand_us_it,
           "measured_reduction": 1 - cand_iters / ref_iters if ref_iters else NAN}

    def needed(us_per_iteration):
        if not (is_number(us_per_iteration) and us_per_iteration > 0 and ref_iters):
            return NAN
        return 1 - (ref_total - init) * 1e3 / (us_per_iteration * ref_iters)
    out["needed_reduction"] = needed(cand_us_it)
    out["needed_reduction_at_ref_cost"] = needed(ref_us_it)
    return out


def sizes_rows(table, config_path, reference):
    """One row per network of the size study: label, parameters (from the model card beside the
    model file the sweep config names), the initializer time and the changes vs reference."""
    try:
        with open(config_path) as f:
            planners = json.load(f).get("planners", [])
    except (OSError, ValueError):
        planners = []
    rows = []
    for planner in planners:
        label = planner.get("label")
        model = (planner.get("params") or {}).get("model_path")
        c = solves_cell(table, label)
        if label == reference or c is None or not model:
            continue
        params = NAN
        try:
            with open(os.path.splitext(model)[0] + ".json") as f:
                params = json.load(f).get("model", {}).get("parameter_count", NAN)
        except (OSError, ValueError):
            pass
        rows.append({"label": label, "params": params, "init_ms": num(c.get("init_ms_mean")),
                     "iterations": paired(c, "iterations_vs_reference"),
                     "time": paired(c, "time_vs_reference"),
                     "opt_us_per_iteration": num(c.get("opt_us_per_iteration")), "cell": c})
    return rows


def tradeoff_figure(rows, ref, path):
    """Iteration reduction against initializer time for each network of the size study, with the
    break-even lines of the reference's total time: above a line, a network would be faster."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ref_total, ref_iters = num(ref.get("total_ms_mean")), num(ref.get("total_iterations_mean"))
    xs = [r["init_ms"] for r in rows if is_number(r["init_ms"])]
    x_max = max(xs + [ref_total * 0.5]) * 1.3
    grid = [x_max * i / 100 for i in range(101)]
    lines = [("NEO iterations at Baseline's cost per iteration",
              num(ref.get("opt_us_per_iteration")), "--")]
    for r in rows:
        if r["label"] == "NEO-default":
            lines.append(("at the default network's cost per iteration",
                          r["opt_us_per_iteration"], ":"))
    for text, us_it, style in lines:
        if is_number(us_it) and us_it > 0:
            ys = [100 * (1 - (ref_total - x) * 1e3 / (us_it * ref_iters)) for x in grid]
            ax.plot(grid, ys, style, color="gray", label="break-even, " + text)
    for r in rows:
        y = -100 * r["iterations"].rc if is_number(r["iterations"].rc) else NAN
        size = 30 + 120 * (r["params"] / 1e5 if is_number(r["params"]) else 0.3)
        ax.scatter([r["init_ms"]], [y], s=size, zorder=3)
        params = f"{r['params'] / 1e3:.0f}k" if is_number(r["params"]) else "?"
        ax.annotate(f"{r['label']} ({params} params)\ntotal {pct(r['time'].rc)}",
                    (r["init_ms"], y), textcoords="offset points", xytext=(6, -4), fontsize=7)
    ax.set_xlabel("initializer time per replan (ms, mean; depth downsampling + network)")
    ax.set_ylabel("iterations saved vs Baseline (%, primary)")
    ax.set_xlim(0, x_max)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("Network size vs iterations saved vs total time (validation worlds)", fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def break_even_section(solves_path, table, reference, candidate, sizes=None):
    """The time claim settled on the timing study: whether the candidate's total replanning time
    (inference included) is below the reference's, and else the measured break-even. `sizes`:
    (path, table, config path, figure path, figure link) of the network-size study on
    validation worlds."""
    out = ["## Replanning time: the break-even\n"]
    ref, cand = solves_cell(table, reference), solves_cell(table, candidate)
    if ref is None or cand is None:
        out.append(f"`{solves_path}` lacks {reference!r} or {candidate!r}: not measured.\n")
        return "\n".join(out)
    total = paired(cand, "time_vs_reference")
    opt = paired(cand, "opt_time_vs_reference")
    b = break_even(ref, cand)
    be = cand.get("break_even_bootstrap95")
    be_text = (f"{fmt(1e3 * num(cand.get('break_even_ms')), 1)} [{fmt(1e3 * num(be[0]), 1)}, "
               f"{fmt(1e3 * num(be[1]), 1)}]" if isinstance(be, list) and len(be) == 2 else "-")
    wins = is_number(total.rc) and total.rc < 0 and is_number(total.p) and total.p < 0.05
    verdict = (f"**{candidate} is faster**" if wins else f"**{candidate} is not faster**")
    out.append("| quantity | value |")
    out.append("|---|---:|")
    rows = [
        (f"total time vs {reference}, inference included (primary)", change_text(total)),
        (f"optimizer time alone vs {reference} (primary)", change_text(opt)),
        (f"{reference} total time per problem (ms, mean)", fmt(b["ref_total_ms"], 4)),
        (f"{candidate} initializer time per problem (ms, mean)", fmt(b["init_ms"], 4)),
        (f"{candidate} optimizer time per problem (ms, mean)", fmt(b["opt_ms"], 4)),
        ("break-even initializer budget (ms): reference total - candidate optimizer",
         fmt(b["budget_ms"], 4)),
        ("the same, per problem paired, mean [cluster bootstrap 95%] (us)", be_text),
        ("iterations saved, measured (all problems)", share(b["measured_reduction"])),
        (f"iterations saved needed at today's initializer time, at {candidate}'s cost per "
         "iteration", share(b["needed_reduction"])),
        ("the same, if its iterations cost what the reference's do", share(
            b["needed_reduction_at_ref_cost"])),
        (f"optimizer us / iteration, {reference} / {candidate}",
         f"{fmt(b['ref_us_per_iteration'], 2)} / {fmt(b['cand_us_per_iteration'], 2)}"),
    ]
    for name, value in rows:
        out.append(f"| {md_cell(name)} | {md_cell(value)} |")
    out.append("")
    budget = b["budget_ms"]
    out.append(
        f"{verdict} than {reference} on the timing study ({change_text(total)}). " + (
            "" if wins else
            f"It would break even with an initializer of {fmt(budget * 1e3, 1)} us per problem "
            f"(the paired budget's mean and 95% interval: {be_text} us; "
            f"today {fmt(b['init_ms'] * 1e3, 1)} us), or, at today's initializer time, with "
            f"{share(b['needed_reduction'])} fewer iterations than {reference} (measured: "
            f"{share(b['measured_reduction'])})."))
    out.append("")
    out.append(
        f"Source: `{solves_path}`, the timing study (each problem solved after a warm-up, the "
        "median of its timed repeats, one pinned CPU, `--jobs 1`: the hot regime, one run; the "
        "cold regime and the pooled runs are the section above). Changes: paired over the "
        "problems both planners solved acceptably, [95% CI], permutation p, Wilcoxon p, n "
        "pairs, clusters. Break-even "
        "quantities use means over all problems: budget = reference total time - candidate "
        "optimizer time; the iteration reduction needed = 1 - (reference total - candidate "
        "initializer) / (cost per iteration x reference iterations, all starts).\n")
    if sizes:
        out.append(sizes_subsection(*sizes))
    return "\n".join(out)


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
    out.append("")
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
    out.append(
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


def ablation_section(pl, vs_neo_path, vs_neo, ref, cand, ablations):
    """Space-only and time-only NEO against the reference and against NEO."""
    out = [f"## Ablations: which half of {cand}'s guess does the work\n"]
    out.append(f"| planner | flights | success [Wilson 95%] | iterations vs {ref}, primary | "
               f"replanning time vs {ref}, primary | iterations vs {cand}, primary | replanning "
               f"time vs {cand}, primary | cost vs {cand}, primary |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|")
    for label in [cand] + ablations:
        c, n = pl.cell("all", label), vs_neo.cell("all", label) if vs_neo else None
        if c is None:
            continue
        vs_cand = (["reference"] * 3 if label == cand else
                   [change_text(paired(n, key)) for key in COMPARISONS_REQUIRED])
        row = [label, str(success_of(c)[1]), success_text(c),
               change_text(paired(c, "iterations_vs_reference")),
               change_text(paired(c, "replan_time_vs_reference"))] + vs_cand
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Sources: `{pl.path}` (against {ref}) and `{vs_neo_path}` (the same flights against "
        f"{cand}). Space-only: {cand}'s waypoints with the uniform guess's durations; time-only: "
        f"the uniform waypoints with {cand}'s durations (`neural` with params `use`: "
        "\"waypoints\" / \"durations\"); both run the same network, so their initializer time is "
        f"{cand}'s. They fly 1 run seed per world (the planning-extra sweep), so they pair with "
        f"{ref}'s and {cand}'s flights of that run seed only. Changes: primary, cluster bootstrap "
        "95% interval, permutation p, Wilcoxon p, pairs, clusters.\n")
    return "\n".join(out)


def variance_section(path):
    data = load_script_json(path, "variance-components", "warmstart.variance-components/1",
                            "scripts/variance_components.py --json")
    shares = data.get("mean_within_share_of_paired") or {}
    material = data.get("material") or []
    out = ["## Variance between and within worlds\n"]
    text = ", ".join(f"{name} {share(v, 0)}" for name, v in shares.items())
    out.append(
        f"Share of the variance of the paired {data.get('candidate')} - {data.get('reference')} "
        f"differences that lies within worlds (between run seeds of the same world), mean over "
        f"the scenes: {text}. " + (
            f"**Material** (at least {share(data.get('material_share'), 0)} for "
            f"{', '.join(material)}): one run seed does not stand for a world, so the paper "
            "presets fly 3 run seeds per world (paper-planning.json: Baseline, NEO, Previous; "
            "20 world seeds became 10 x 3 run seeds to stay within the time budget) and the "
            "cluster statistics treat a world's flights as one unit."
            if material else "Not material: the paper presets keep one run seed per world.")
        + f" Per scene and quantity: [`{os.path.basename(path).replace('.json', '.md')}`]"
          f"({os.path.basename(path).replace('.json', '.md')}).\n")
    return "\n".join(out)


def sizes_subsection(path, table, config_path, figure_path, figure_link):
    out = ["### Network size vs iterations saved vs total time (validation worlds; exploratory)\n",
           "**Exploratory**: one training seed per size, while the spread between training "
           "seeds (the section above) is as large as the differences between the sizes; no "
           "size is claimed better than another from it.\n"]
    reference = table.get("reference") or "Baseline"
    rows = sizes_rows(table, config_path, reference)
    ref = solves_cell(table, reference)
    if not rows or ref is None:
        out.append(f"`{path}`: no networks with model cards: not measured.\n")
        return "\n".join(out)
    out.append(f"| network | parameters | initializer (ms, mean) | iterations vs {reference}, "
               f"primary | total time vs {reference}, primary | optimizer us / iteration |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for r in rows:
        params = f"{r['params']:.0f}" if is_number(r["params"]) else "-"
        out.append(f"| {r['label']} | {params} | {fmt(r['init_ms'], 4)} | "
                   f"{md_cell(change_text(r['iterations']))} | {md_cell(change_text(r['time']))} | "
                   f"{fmt(r['opt_us_per_iteration'], 2)} |")
    out.append("")
    if figure_path:
        try:
            tradeoff_figure(rows, ref, figure_path)
            out.append(f"![trade-off]({figure_link})\n")
        except ImportError:
            out.append("(matplotlib is missing: no figure.)\n")
    out.append(
        f"Source: `{path}` (`benchmarks/configs/{os.path.basename(config_path)}`): the "
        "replanning problems of expert flights in the validation worlds (poles 181-188), never "
        "the test worlds, solved under the same timing protocol by Baseline and by networks of "
        "three sizes trained by the same command on the same data (`models/README.md`). The "
        "figure's lines are the break-even of the reference's mean total time there: a network "
        "above a line would be faster than the reference.\n")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Calibration (`warmstart report DIR... --table calibration --format json`,
# reports/calibration_table.cc) and scene difficulty (scripts/scene_difficulty.py --out-json)

# The paper's tracking scenes: poles is the one the px4-iris vehicle's free knobs were fitted on
# (scripts/calibrate_px4_iris.py), forest and bricks are the validation.
CALIBRATION_FIT_SCENE = "poles"
CALIBRATION_TRACKING_SCENES = ["poles", "forest", "bricks"]


def profile_text(name, flights):
    """'paper-faithful (vehicle px4-iris; 360 planning, 60 tracking flights)'."""
    f = flights.get(name) if isinstance(flights.get(name), dict) else {}
    facts = ["no flight.profile"] if name == "default" else []
    facts.append("vehicle " + (", ".join(map(str, f.get("vehicle_models") or [])) or "unknown"))
    counts = [f"{f[k]:.0f} {k}" for k in ("planning", "tracking") if is_number(f.get(k))]
    if counts:
        facts.append(", ".join(counts) + " flights")
    return f"{name} ({'; '.join(facts)})"


def calibration_section(path, table):
    out = ["## Calibration against the paper's absolute numbers\n"]
    cells = [c for c in table.get("cells") or [] if isinstance(c, dict)]
    profiles = [p for p in table.get("profiles") or [] if isinstance(p, str)]
    in_band = table.get("in_band") if isinstance(table.get("in_band"), dict) else {}
    flights = table.get("flights") if isinstance(table.get("flights"), dict) else {}
    if not cells or not profiles:
        out.append(f"`{path}` has no calibration cells or profiles: not measured.\n")
        return "\n".join(out)
    for p in profiles:
        counts = in_band.get(p) if isinstance(in_band.get(p), dict) else {}
        inside, judged = counts.get("inside"), counts.get("cells")
        share = (f"{inside:.0f} of {judged:.0f} cells inside their band"
                 if is_number(inside) and is_number(judged) else "not counted")
        out.append(f"- {profile_text(p, flights)}: {share}")
    out.append("")

    def cell(scene, quantity):
        for c in cells:
            if c.get("scene") == scene and c.get("quantity") == quantity:
                return c
        return None

    out.append("| scene | role | paper: position RMSE with dTf (m) | band | " +
               " | ".join(md_cell(p) for p in profiles) + " |")
    out.append("|---|---|---:|---|" + "---:|" * len(profiles))
    inside_by_profile = {p: {"fit": [], "validation": []} for p in profiles}
    for s in CALIBRATION_TRACKING_SCENES:
        role = "fit" if s == CALIBRATION_FIT_SCENE else "validation"
        c = cell(s, "position_rmse_with_m")
        paper = c.get("paper") if c else PAPER_TRACKING[s]["with"][0]
        band = (c or {}).get("band") or {}
        band_text = (f"[{fmt(band.get('low'))}, {fmt(band.get('high'))}]"
                     if is_number(band.get("low")) and is_number(band.get("high")) else "-")
        row = [s, role, fmt(num(paper)), band_text]
        for p in profiles:
            v = ((c or {}).get("values") or {}).get(p) or {}
            verdict = v.get("verdict") or "n/a"
            if is_number(v.get("value")):
                row.append(f"{fmt(v['value'])} ({verdict})")
                inside_by_profile[p][role].append(verdict == "in band")
            else:
                row.append("not measured" if c is None else "n/a")
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    verdicts = []
    validation_scenes = [s for s in CALIBRATION_TRACKING_SCENES if s != CALIBRATION_FIT_SCENE]
    for p in profiles:
        fit, val = inside_by_profile[p]["fit"], inside_by_profile[p]["validation"]
        if not fit and not val:
            continue
        verdicts.append(
            f"{p}: {CALIBRATION_FIT_SCENE} (fit) " +
            (("inside" if fit[0] else "outside") if fit else "not measured") +
            f", {' and '.join(validation_scenes)} (validation) " +
            (f"{sum(val)} of {len(val)} inside" if val else "not measured"))
    if verdicts:
        out.append("Position RMSE with the foreseeing horizon against its band: " +
                   "; ".join(verdicts) + ".\n")
    bands = table.get("bands") if isinstance(table.get("bands"), dict) else {}
    rule = (bands.get("rmse") or {}).get("rule") if isinstance(bands.get("rmse"), dict) else None
    labels = table.get("labels") if isinstance(table.get("labels"), dict) else {}
    with_label = labels.get("tracking_with", "NEO dTf=1")
    out.append(
        f"Source: `{path}` ([`{os.path.splitext(os.path.basename(path))[0]}.md`]"
        f"({os.path.splitext(os.path.basename(path))[0]}.md) has every quantity and scene: "
        "success, iterations, NEO's changes and cost on the nine planning scenes, position and "
        "velocity RMSE with and without the horizon and their ratios on the three tracking "
        "scenes). A profile is a record's config.flight.profile (\"default\": none, the ideal "
        "vehicle); a cell is inside when this project's value lies in its band (edges "
        "included; n/a cells are not counted). The RMSE here is the tracking table's: the mean "
        f"over the scene's flights (label {with_label!r}, dTf = 1 s, 0.8 s injected delay) of "
        "each flight's position RMSE, measured with the profile's tracking metric "
        "(paper-faithful: flight.tracking_metric = node, the x-y error of the node's estimate "
        "against the set-point sent; no profile: truth, the 3-D error of the true state), "
        f"against the paper's Table tracking_err; band: {rule or 'see the calibration table'}. "
        f"{CALIBRATION_FIT_SCENE.capitalize()} is the scene the px4-iris vehicle's free knobs "
        "(actuator delay, estimator noise, tick drift) were fitted on "
        "(`scripts/calibrate_px4_iris.py`, docs/sim.md), so its cell is not a test; forest and "
        "bricks were not flown by the fit and are the validation.\n")
    return "\n".join(out)


def scene_difficulty_section(path):
    """Two to four sentences from scripts/scene_difficulty.py's JSON
    (warmstart.scene-difficulty/1): on how many measures the paper's worlds are harder or
    easier than all of this project's seeds, per scene, and the most consistent difference."""
    data = load_script_json(path, "scene-difficulty", "warmstart.scene-difficulty/1",
                            "scripts/scene_difficulty.py --out-json")
    out = ["## Scene difficulty: this project's scenes vs the paper's worlds\n"]
    measures = {m.get("key"): m for m in data.get("measures") or [] if isinstance(m, dict)}
    directed = {k for k, m in measures.items() if m.get("harder_when") in (1, -1)}
    scenes = data.get("scenes") if isinstance(data.get("scenes"), dict) else {}
    seeds = data.get("seeds") if isinstance(data.get("seeds"), list) else []
    per_scene, harder_in = [], {}
    total = {"paper harder": 0, "paper easier": 0, "in range": 0}
    for name, s in scenes.items():
        comparison = (s or {}).get("comparison") or {}
        n = {"paper harder": 0, "paper easier": 0, "in range": 0}
        for key, c in comparison.items():
            if key in directed and isinstance(c, dict) and c.get("verdict") in n:
                n[c["verdict"]] += 1
                if c["verdict"] == "paper harder":
                    harder_in.setdefault(key, []).append(c)
        if sum(n.values()):
            per_scene.append((name, n))
            for k in total:
                total[k] += n[k]
    if not per_scene:
        out.append(f"`{path}` compares no scene with a measured paper world: not measured.\n")
        return "\n".join(out)
    compared = sum(total.values())

    def plural(n, word):
        return f"{n} {word}" + ("" if n == 1 else "s")

    text = [
        f"At the flight plane, over {plural(len(per_scene), 'scene')} "
        f"({plural(len(seeds), 'world seed')} each) and {compared} scene-measure comparisons "
        f"with a difficulty direction, the paper's world is harder than every one of this "
        f"project's seeds in {total['paper harder']}, easier than every seed in "
        f"{total['paper easier']} and within the seeds' range in {total['in range']}."]
    harder_more = sum(1 for _, n in per_scene if n["paper harder"] > n["paper easier"])
    easier_more = sum(1 for _, n in per_scene if n["paper easier"] > n["paper harder"])
    text.append(
        "Per scene, measures on which it is harder / easier than every seed: " +
        ", ".join(f"{s} {n['paper harder']}/{n['paper easier']}" for s, n in per_scene) +
        f"; harder on more in {harder_more} of {plural(len(per_scene), 'scene')}, easier on "
        f"more in {easier_more}.")
    if harder_in:
        key = max(harder_in, key=lambda k: (len(harder_in[k]), -list(measures).index(k)))
        rel = [c["paper"] / c["ours_mean"] - 1 for c in harder_in[key]
               if is_number(c.get("paper")) and is_number(c.get("ours_mean")) and c["ours_mean"]]
        label = measures[key].get("label", key)
        text.append(
            f"The most frequent such difference is the {label}: the paper's world lies beyond "
            f"all the seeds, on the harder side, in "
            f"{len(harder_in[key])} of {plural(len(per_scene), 'scene')}"
            + (f", its value {pct(mean(rel))} against the seeds' mean on average (mean over "
               "those scenes)" if rel else "") + ".")
    text.append("These are geometric measures only; they do not by themselves say how much of a "
                "success-rate gap the geometry explains.")
    out.append(" ".join(text))
    out.append("")
    base = os.path.splitext(os.path.basename(path))[0]
    out.append(f"Source: `{path}` ([`{base}.md`]({base}.md) has every measure, scene and seed, "
               "and what the paper's text and the reference implementation's generator say): "
               "each scene's worlds generated here for every seed, measured beside the "
               "reference repository's world file of the same scene; \"harder than every "
               "seed\" means beyond the seeds' whole range in the direction that makes "
               "planning from the straight line harder.\n")
    return "\n".join(out)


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
    parser.add_argument("--noretry",
                        help="report --table planning --format json of the same scenes flown "
                             "with flight.retry = off (optional): adds 'Protocol: retry on vs "
                             "off'")
    parser.add_argument("--tracking", help="report --table tracking --format json (optional)")
    parser.add_argument("--solves", help="report --table solves --format json (optional)")
    parser.add_argument("--seeds",
                        help="report --table solves --format json of neural-seeds-test.json "
                             "(optional): the held-out spread over training seeds")
    parser.add_argument("--sizes", help="report --table solves --format json of the network-size "
                        "study on validation worlds (models/sizes/validation.json)")
    parser.add_argument("--sizes-config", default="benchmarks/configs/neural-sizes-val.json",
                        help="the size study's sweep config (which model each label is)")
    parser.add_argument("--tradeoff-figure",
                        help="write the network-size / iterations / time figure here (PNG)")
    parser.add_argument("--shipped-card", default="models/neo-poles.json",
                        help="the shipped model's card (its training seed is marked)")
    parser.add_argument("--solver-sensitivity",
                        help="scripts/solver_sensitivity.py --json output (optional): adds "
                             "'Solver sensitivity of the iteration claim'")
    parser.add_argument("--calibration",
                        help="report --table calibration --format json (optional): adds "
                             "'Calibration against the paper's absolute numbers'")
    parser.add_argument("--scene-difficulty",
                        help="scripts/scene_difficulty.py --out-json output (optional): adds "
                             "'Scene difficulty: this project's scenes vs the paper's worlds'")
    parser.add_argument("--timing", help="timing.md written by scripts/reproduce-paper.sh")
    parser.add_argument("--versus-previous",
                        help="report --table planning --reference Previous --format json of the "
                             "same flights (optional): adds the candidate-vs-Previous claim row")
    parser.add_argument("--versus-neo",
                        help="report --table planning --reference NEO --format json of the same "
                             "flights (optional): adds the ablations section")
    parser.add_argument("--ablations", default="NEO space-only,NEO time-only",
                        help="comma-separated labels of the ablation planners")
    parser.add_argument("--solves-hot", help="report --table solves --format json of the hot "
                        "timing runs pooled (needs --solves-cold): the time claim is then judged "
                        "on the cold regime")
    parser.add_argument("--solves-cold", help="the same of the cold timing runs pooled")
    parser.add_argument("--variance", help="scripts/variance_components.py --json output")
    parser.add_argument("--cache-benchmark", default="benchmarks/paper/neural-cold-cache.json",
                        help="neural_benchmark --benchmark_out JSON with BM_NeuralInitialize/0 "
                             "and /16384 and BM_SteadyClockNow (the cache's share of the gap)")
    parser.add_argument("--reference", default="Baseline", help="reference planner label")
    parser.add_argument("--candidate", default="NEO", help="candidate planner label")
    parser.add_argument("--tracking-without", default="NEO dTf=0",
                        help="tracking label without the foreseeing horizon")
    parser.add_argument("--tracking-with", default="NEO dTf=1",
                        help="tracking label with the foreseeing horizon")
    parser.add_argument("--alpha", type=float, default=0.05,
                        help="significance level of the paired Wilcoxon and McNemar tests "
                             "(per scene: Holm-adjusted p; default 0.05)")
    parser.add_argument("--success-tolerance", type=float, default=0.05,
                        help="largest success-rate drop counted as 'not lower' (default 0.05: "
                             "one flight in twenty)")
    parser.add_argument("--cost-bar", type=float, default=0.01,
                        help="largest relative cost increase counted as the paper's claim "
                             "(default 0.01)")
    parser.add_argument("--protocol", default=DEFAULT_PROTOCOL,
                        help="the flight protocol of the planning (and tracking, solves) runs, "
                             "in words, for the tables' definitions (default: the paper's "
                             "reference retry protocol, flight.retry = paper)")
    parser.add_argument("-o", "--output", help="write here instead of stdout")
    args = parser.parse_args()

    pl = Planning(load_table(args.planning, "planning"), args.planning)
    for label in (args.reference, args.candidate):
        if label not in pl.planners:
            sys.exit(f"{args.planning}: no planner {label!r} (planners: "
                     f"{', '.join(map(str, pl.planners))}); set --reference / --candidate")
    protocol = args.protocol.strip().rstrip(".")

    parts = ["# Paper claims, measured\n",
             "Generated by `scripts/paper_summary.py` from the `warmstart report` JSON files of "
             "`scripts/reproduce-paper.sh`; do not edit by hand.\n"]
    timing = None
    hot = cold = None
    if args.solves_hot and args.solves_cold:
        hot = load_table(args.solves_hot, "solves", strict=False)
        cold = load_table(args.solves_cold, "solves", strict=False)
        timing = (paired(solves_cell(cold, args.candidate), "time_vs_reference"),
                  paired(solves_cell(hot, args.candidate), "time_vs_reference"))
    rival = None
    if args.versus_previous:
        rival_pl = Planning(load_table(args.versus_previous, "planning"), args.versus_previous)
        rival = (rival_pl.reference, rival_pl)
    parts.append(planning_section(pl, args.reference, args.candidate, args.alpha,
                                  args.success_tolerance, args.cost_bar, protocol, timing, rival))
    parts.append(per_scene_section(pl, args.reference, args.candidate, protocol))
    parts.append(planners_section(pl, protocol))
    if args.noretry:
        parts.append(optional_section(args.noretry, "Protocol: retry on vs off", lambda: (
            protocol_section(pl, Planning(load_table(args.noretry, "planning"), args.noretry),
                             args.reference, args.candidate, protocol))))
    if args.tracking:
        parts.append(optional_section(args.tracking, "Tracking", lambda: tracking_section(
            load_table(args.tracking, "tracking"), args.tracking, args.tracking_without,
            args.tracking_with, protocol)))
    solves = None
    if args.solves:
        if os.path.exists(args.solves):
            solves = load_table(args.solves, "solves", strict=False)
            parts.append(solves_section(args.solves, solves, protocol))
        else:
            parts.append(f"## Solves\n\n`{args.solves}` not found: not measured.\n")
    if solves is not None:
        sizes = None
        if args.sizes and os.path.exists(args.sizes):
            link = args.tradeoff_figure
            if link and args.output:
                link = os.path.relpath(os.path.abspath(link),
                                       os.path.dirname(os.path.abspath(args.output)))
            sizes = (args.sizes, load_table(args.sizes, "solves", strict=False),
                     args.sizes_config, args.tradeoff_figure, link)
        parts.append(break_even_section(args.solves, solves, args.reference, args.candidate,
                                        sizes))
    if hot is not None:
        parts.append(timing_regimes_section(
            args.solves_hot, hot, args.solves_cold, cold, pl, args.reference,
            [p for p in (args.candidate, "Previous") if solves_cell(hot, p) is not None],
            args.cache_benchmark if os.path.exists(args.cache_benchmark) else None))
    ablations = [a for a in args.ablations.split(",") if a and a in pl.planners]
    if args.versus_neo and ablations:
        parts.append(ablation_section(
            pl, args.versus_neo, Planning(load_table(args.versus_neo, "planning"), args.versus_neo),
            args.reference, args.candidate, ablations))
    if args.variance:
        parts.append(optional_section(args.variance, "Variance between and within worlds",
                                      lambda: variance_section(args.variance)))
    if args.seeds:
        parts.append(optional_section(args.seeds, "Held-out spread over training seeds",
                                      lambda: seeds_section(args.seeds, load_table(
                                          args.seeds, "solves", strict=False), args.shipped_card)))
    if args.solver_sensitivity:
        parts.append(optional_section(args.solver_sensitivity,
                                      "Solver sensitivity of the iteration claim",
                                      lambda: solver_sensitivity_section(args.solver_sensitivity)))
    if args.calibration:
        parts.append(optional_section(args.calibration,
                                      "Calibration against the paper's absolute numbers",
                                      lambda: calibration_section(args.calibration, load_table(
                                          args.calibration, "calibration"))))
    if args.scene_difficulty:
        parts.append(optional_section(args.scene_difficulty,
                                      "Scene difficulty: this project's scenes vs the paper's "
                                      "worlds",
                                      lambda: scene_difficulty_section(args.scene_difficulty)))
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
