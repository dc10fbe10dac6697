#!/usr/bin/env python3
"""A compact headline table of a planning report: one row per planner, every scene pooled.

  scripts/headline_table.py REPORT_JSON [--reference PLANNER]

REPORT_JSON is what `warmstart report DIR... --table planning --format json -o REPORT_JSON`
writes (top-level key "planning"). Only the pooled scene "all" is shown, as a Markdown table of at
most 12 rows: flights, success with its Wilson 95% interval, iterations per replan, replanning
time and trajectory cost (means over successful flights with their bootstrap 95% intervals), and
the primary paired change against the reference planner (flights both planners completed) in
iterations, replanning time and cost. The full per-scene table is `warmstart report` in Markdown.

--reference: the planner the changes are against; by default the report's own ("reference",
else Baseline). The report holds changes against its own reference only: naming another planner
leaves the change columns out (rerun `warmstart report --reference PLANNER` for those).

Fields a report lacks (older reports have no clusters, for one) show as "-". Standard library
only. Bad input (no such file, not JSON, no "planning" key) is a one-line error, exit status 2.
"""
import argparse
import json
import math
import sys

MAX_ROWS = 12
POOLED = "all"
KEY = "planning"
CHANGES = [("iterations", "iterations_vs_reference"),
           ("replanning time", "replan_time_vs_reference"),
           ("cost", "cost_vs_reference")]


class InputError(Exception):
    pass


def number(value):
    """A finite float, or None (absent, null, not a number)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def fixed(value, digits):
    """`value` with `digits` decimals; "-" when absent (as the C++ tables' Fixed)."""
    value = number(value)
    return "-" if value is None else f"{value:.{digits}f}"


def percent(fraction):
    """A signed percentage with one decimal, "+12.5%" (as the C++ tables' Percent)."""
    fraction = number(fraction)
    if fraction is None:
        return "-"
    return f"{'+' if fraction >= 0 else ''}{100 * fraction:.1f}%"


def pair(value):
    """The two ends of an interval [lo, hi], (None, None) when absent."""
    if isinstance(value, (list, tuple)) and len(value) == 2:
        return value[0], value[1]
    return None, None


def with_interval(value, interval, show):
    """"value [lo, hi]", an absent end "-" (as the C++ tables); "-" when the value is absent."""
    lo, hi = pair(interval)
    if number(value) is None:
        return "-"
    return f"{show(value)} [{show(lo)}, {show(hi)}]"


def success_text(cell):
    successes, flights = cell.get("successes"), cell.get("flights")
    count = (f"{successes}/{flights}" if isinstance(successes, int) and isinstance(flights, int)
             else fixed(cell.get("success_rate"), 2))
    lo, hi = pair(cell.get("success_wilson95"))
    return "-" if count == "-" else f"{count} [{fixed(lo, 2)}, {fixed(hi, 2)}]"


def mean_text(cell, key, digits):
    """Mean over successful flights [bootstrap 95%], "-" when there are none."""
    m = cell.get(key)
    if not isinstance(m, dict) or m.get("count_successful") == 0:
        return "-"
    return with_interval(m.get("mean_successful"), m.get("bootstrap95_successful"),
                         lambda v: fixed(v, digits))


def primary(cell, key):
    """The primary ("completed") paired change of `key`, or None."""
    c = cell.get(key)
    c = c.get("completed") if isinstance(c, dict) else None
    return c if isinstance(c, dict) else None


def change_text(cell, key):
    c = primary(cell, key)
    if c is None:
        return "-"
    if c.get("pairs") == 0:
        return "- (n=0)"
    return with_interval(c.get("relative_change"), c.get("bootstrap95"), percent)


def load(path):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror or e}); expected the JSON of "
                         f"`warmstart report DIR --table planning --format json` (key "
                         f"\"{KEY}\")")
    try:
        report = json.loads(text)
    except ValueError as e:
        raise InputError(f"{path}: not JSON ({e}); expected the JSON of `warmstart report DIR "
                         f"--table planning --format json` (key \"{KEY}\")")
    if not isinstance(report, dict) or not isinstance(report.get(KEY), dict):
        raise InputError(f"{path}: no \"{KEY}\" key (an object) at the top level; expected the "
                         f"JSON of `warmstart report DIR --table planning --format json`")
    table = report[KEY]
    cells = table.get("cells")
    if not isinstance(cells, list):
        raise InputError(f"{path}: \"{KEY}\" has no \"cells\" list")
    pooled = [c for c in cells if isinstance(c, dict) and c.get("scene") == POOLED]
    if not pooled:
        raise InputError(f"{path}: \"{KEY}\".cells has no cell of the pooled scene \"{POOLED}\"")
    return table, pooled


def planner_order(table, pooled):
    by_name = {str(c.get("planner")): c for c in pooled}
    order = [str(p) for p in table.get("planners") or [] if str(p) in by_name]
    order += [name for name in by_name if name not in order]
    return [by_name[name] for name in order]


def cluster_note(cells):
    """"180 (76-164 with both completed)": the comparisons' cluster counts, all flights (then
    flights both planners completed), as one count or a range over the planners."""
    def counts(scope):
        out = []
        for cell in cells:
            for _, key in CHANGES:
                c = cell.get(key)
                c = c.get(scope) if isinstance(c, dict) else None
                if isinstance(c, dict) and isinstance(c.get("clusters"), int):
                    out.append(c["clusters"])
        return out

    def span(values):
        lo, hi = min(values), max(values)
        return str(lo) if lo == hi else f"{lo}-{hi}"

    every, completed = counts("all"), counts("completed")
    if not every and not completed:
        return "- (not in this report)"
    text = span(every) if every else "-"
    return text + (f" ({span(completed)} with both completed)" if completed else "")


def headline(table, pooled, reference_arg):
    lines = []
    own = table.get("reference")
    reference = reference_arg or own or "Baseline"
    cells = planner_order(table, pooled)
    names = [str(c.get("planner")) for c in cells]
    has_reference = reference in names
    if own and reference != own:
        note = (f"The report's changes are against {own}, not {reference}: change columns left "
                f"out (rerun `warmstart report --reference {reference}` for them).")
        with_changes = False
    elif not has_reference:
        note = (f"No reference planner {reference} in this report: change columns left out.")
        with_changes = False
    else:
        note = None
        with_changes = True

    shown = cells
    if len(cells) > MAX_ROWS:
        shown = cells[:MAX_ROWS - 1]
        if has_reference and reference not in [str(c.get("planner")) for c in shown]:
            shown = shown[:-1] + [cells[names.index(reference)]]
    scenes = [s for s in table.get("scenes") or [] if s != POOLED]
    lines.append(f"Planning, every scene pooled (\"{POOLED}\""
                 + (f", {len(scenes)} scenes" if scenes else "") + "): means over successful "
                 "flights [bootstrap 95%]")
    lines.append("")
    head = ["planner", "flights", "success [Wilson 95%]", "iterations per replan [95% CI]",
            "replanning time ms [95% CI]", "cost [95% CI]"]
    if with_changes:
        head += [f"{label} vs {reference}" for label, _ in CHANGES]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---|" + "---:|" * (len(head) - 1))
    for cell in shown:
        name = str(cell.get("planner"))
        flights = cell.get("flights")
        row = [name, str(flights) if isinstance(flights, int) else "-", success_text(cell),
               mean_text(cell, "iterations", 2), mean_text(cell, "replan_time_ms", 3),
               mean_text(cell, "trajectory_cost", 1)]
        if with_changes:
            row += (["reference"] * len(CHANGES) if name == reference
                    else [change_text(cell, key) for _, key in CHANGES])
        lines.append("| " + " | ".join(row) + " |")
    if len(shown) < len(cells):
        lines.append(f"... {len(cells) - len(shown)} more planners in the full table")
    lines.append("")
    if with_changes:
        others = [c for c in cells if str(c.get("planner")) != reference]
        lines.append(f"Change vs {reference}: ratio of paired means minus one over flights both "
                     f"planners completed, cluster bootstrap 95% interval; clusters = world seeds "
                     f"(scene x world seed): {cluster_note(others)}.")
    else:
        lines.append(note)
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("report", metavar="REPORT_JSON")
    parser.add_argument("--reference", help="the reference planner (default: the report's, "
                        "else Baseline)")
    args = parser.parse_args()
    try:
        table, pooled = load(args.report)
    except InputError as e:
        print(f"headline_table: {e}", file=sys.stderr)
        sys.exit(2)
    print(headline(table, pooled, args.reference))


if __name__ == "__main__":
    main()
