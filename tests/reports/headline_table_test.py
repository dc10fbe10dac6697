#!/usr/bin/env python3
"""Tests scripts/headline_table.py on small hand-written planning reports (the JSON of
`warmstart report --table planning --format json`): the rows of the pooled scene "all" and only
those, the change text against the reference, "-" for the fields an older report lacks, the
12-row limit, a report without its reference planner, and that bad input (no such file, not
JSON, no "planning" key) is a one-line error naming the file, exit status 2.

  headline_table_test.py [--source REPO] [--work DIR]
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_test import check, close, run_checks  # noqa: E402,F401



def summary(mean, lo, hi, count=10):
    return {"mean_successful": mean, "bootstrap95_successful": [lo, hi],
            "count_successful": count, "mean_all": mean, "count_all": count}


def paired(change, lo, hi, pairs=9, clusters=9):
    return {"pairs": pairs, "clusters": clusters, "relative_change": change,
            "bootstrap95": [lo, hi], "permutation_p": 0.01, "wilcoxon_p": 0.02,
            "design_effect": 1.0}


def cell(planner, scene="all", flights=10, successes=9, iterations=12.3456, time_ms=0.45678,
         cost=66.25, changes=None):
    c = {"scene": scene, "planner": planner, "flights": flights, "successes": successes,
         "success_rate": successes / flights, "success_wilson95": [0.596, 0.982],
         "iterations": summary(iterations, iterations - 0.5, iterations + 0.5, successes),
         "replan_time_ms": summary(time_ms, time_ms - 0.01, time_ms + 0.02, successes),
         "trajectory_cost": summary(cost, cost - 5, cost + 5, successes)}
    if changes is not None:
        it, tm, co = changes
        c["iterations_vs_reference"] = {"completed": paired(*it),
                                        "all": paired(0.5, 0.4, 0.6, 10, 10)}
        c["replan_time_vs_reference"] = {"completed": paired(*tm),
                                         "all": paired(0.5, 0.4, 0.6, 10, 10)}
        c["cost_vs_reference"] = {"completed": paired(*co),
                                  "all": paired(0.5, 0.4, 0.6, 10, 10)}
        c["success_vs_reference"] = {"difference": 0.0, "newcombe90": [-0.1, 0.1],
                                     "equivalent": False, "clusters": 10}
    return c


def report(cells, planners, reference="Baseline"):
    return {"planning": {"schema": "warmstart.report/1", "table": "planning",
                         "reference": reference, "planners": planners,
                         "scenes": ["poles", "forest", "all"], "cells": cells}}


NEO_CHANGES = ((-0.101, -0.117, -0.084), (0.2581, 0.1702, 0.3470), (-0.3123, -0.429, -0.191))


def main_report():
    """Baseline (reference), NEO and Geo pooled; a poles cell that must not be shown; Geo's
    completed iterations change has no pairs, its cost change no interval."""
    geo_changes = ((0.0, 0.0, 0.0, 0, 0), (0.148, 0.071, 0.227, 8, 8), (-0.241, None, None))
    cells = [cell("Baseline", scene="poles", iterations=99.0),
             cell("Baseline"),
             cell("NEO", iterations=11.6111, time_ms=0.572, cost=50.44, successes=10,
                  changes=NEO_CHANGES),
             cell("Geo", iterations=11.84, time_ms=0.5444, cost=52.75, changes=geo_changes)]
    cells[3]["trajectory_cost"]["count_successful"] = 0
    return report(cells, ["Baseline", "NEO", "Geo"])


def run(script, path, *args):
    return subprocess.run([sys.executable, script, path] + list(args), capture_output=True,
                          text=True)


def write(work, name, content):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(content if isinstance(content, str) else json.dumps(content))
    return path


def table_rows(stdout):
    return [line for line in stdout.splitlines() if line.startswith("| ")][1:]  # no header


def check_main(script, work):
    r = run(script, write(work, "main.json", main_report()))
    check(r.returncode == 0, f"main: exited {r.returncode}: {r.stderr[-800:]}")
    rows = table_rows(r.stdout)
    header = next((line for line in r.stdout.splitlines() if line.startswith("| planner")), "")
    check(header == "| planner | flights | success [Wilson 95%] | iterations per replan "
          "[95% CI] | replanning time ms [95% CI] | cost [95% CI] | iterations vs Baseline | "
          "replanning time vs Baseline | cost vs Baseline |", f"main: header {header!r}")
    expected = [
        "| Baseline | 10 | 9/10 [0.60, 0.98] | 12.35 [11.85, 12.85] | 0.457 [0.447, 0.477] | "
        "66.2 [61.2, 71.2] | reference | reference | reference |",
        "| NEO | 10 | 10/10 [0.60, 0.98] | 11.61 [11.11, 12.11] | 0.572 [0.562, 0.592] | "
        "50.4 [45.4, 55.4] | -10.1% [-11.7%, -8.4%] | +25.8% [+17.0%, +34.7%] | "
        "-31.2% [-42.9%, -19.1%] |",
        "| Geo | 10 | 9/10 [0.60, 0.98] | 11.84 [11.34, 12.34] | 0.544 [0.534, 0.564] | - | "
        "- (n=0) | +14.8% [+7.1%, +22.7%] | -24.1% [-, -] |"]
    check(rows == expected, "main: rows\n  " + "\n  ".join(rows) + "\nexpected\n  " +
          "\n  ".join(expected))
    check("99.00" not in r.stdout, "main: a per-scene cell (poles) was shown")
    note = r.stdout.strip().splitlines()[-1]
    for text in ("Change vs Baseline: ratio of paired means minus one over flights both "
                 "planners completed", "cluster bootstrap 95% interval",
                 "clusters = world seeds", ": 10 (0-9 with both completed)."):
        check(text in note, f"main: the note lacks {text!r}: {note!r}")
    check("more planners" not in r.stdout, "main: truncated 3 planners")


def check_old_report(script, work):
    """An older report: no clusters, no intervals of the changes, no Wilson interval."""
    neo = cell("NEO", changes=NEO_CHANGES)
    for key in ("iterations_vs_reference", "replan_time_vs_reference", "cost_vs_reference"):
        for scope in neo[key].values():
            del scope["clusters"]
    del neo["iterations_vs_reference"]["completed"]["bootstrap95"]
    del neo["cost_vs_reference"]
    del neo["success_wilson95"]
    r = run(script, write(work, "old.json", report([cell("Baseline"), neo], ["Baseline", "NEO"])))
    check(r.returncode == 0, f"old: exited {r.returncode}: {r.stderr[-800:]}")
    rows = table_rows(r.stdout)
    check(len(rows) == 2 and
          rows[1].startswith("| NEO | 10 | 9/10 [-, -] | 12.35 [11.85, 12.85] |") and
          rows[1].endswith("| -10.1% [-, -] | +25.8% [+17.0%, +34.7%] | - |"),
          f"old: NEO row {rows}")
    check("- (not in this report)" in r.stdout, f"old: cluster count not '-': {r.stdout}")


def check_limit(script, work):
    names = ["Baseline"] + [f"P{i:02d}" for i in range(1, 15)]  # 15 planners
    cells = [cell(n, changes=None if n == "Baseline" else NEO_CHANGES) for n in names]
    r = run(script, write(work, "many.json", report(cells, names)))
    check(r.returncode == 0, f"limit: exited {r.returncode}: {r.stderr[-800:]}")
    rows = table_rows(r.stdout)
    more = [line for line in r.stdout.splitlines() if "more planners" in line]
    check(len(rows) == 11 and rows[0].startswith("| Baseline |") and
          rows[-1].startswith("| P10 |"), f"limit: {len(rows)} rows: {rows}")
    check(more == ["... 4 more planners in the full table"], f"limit: truncation line {more}")
    check(len(rows) + len(more) <= 12, "limit: more than 12 rows")

    # The reference last in the report's order: still shown when the table is cut.
    order = names[1:] + ["Baseline"]
    r = run(script, write(work, "many-last.json", report(cells, order)))
    rows = table_rows(r.stdout)
    check(len(rows) == 11 and rows[-1].startswith("| Baseline |") and
          "reference" in rows[-1], f"limit: reference cut off: {rows}")

    twelve = names[:12]
    r = run(script, write(work, "twelve.json", report(cells[:12], twelve)))
    rows = table_rows(r.stdout)
    check(len(rows) == 12 and "more planners" not in r.stdout, f"limit: 12 planners cut: {rows}")


def check_no_reference(script, work):
    cells = [cell("Geo"), cell("NEO")]
    r = run(script, write(work, "noref.json", report(cells, ["Geo", "NEO"])))
    check(r.returncode == 0, f"no reference: exited {r.returncode}: {r.stderr[-800:]}")
    rows = table_rows(r.stdout)
    check(len(rows) == 2 and all(row.count("|") == 7 for row in rows),
          f"no reference: change columns shown: {rows}")
    check("No reference planner Baseline in this report: change columns left out." in r.stdout,
          f"no reference: not said: {r.stdout}")
    # Another planner than the report's own reference: its changes are not against that one.
    r = run(script, write(work, "other.json", main_report()), "--reference", "NEO")
    rows = table_rows(r.stdout)
    check(r.returncode == 0 and rows and all(row.count("|") == 7 for row in rows) and
          "against Baseline, not NEO" in r.stdout, f"--reference NEO: {r.stdout}")


def check_errors(script, work):
    def expect_error(name, path, needle):
        r = run(script, path)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2 and len(lines) == 1 and path in r.stderr and needle in r.stderr
              and not r.stdout, f"{name}: exited {r.returncode}, stderr {r.stderr!r}; expected "
              f"status 2 and one line with {path} and {needle!r}")

    expect_error("missing file", os.path.join(work, "no-such-report.json"), '"planning"')
    expect_error("not JSON", write(work, "torn.json", '{"planning": {'), "not JSON")
    expect_error("no planning key", write(work, "tracking.json", {"tracking": {"cells": []}}),
                 'no "planning" key')
    expect_error("no pooled cells", write(work, "nopooled.json",
                                          report([cell("Baseline", scene="poles")], ["Baseline"])),
                 '"all"')


def main():
    run_checks(__doc__, "headline_table.py",
               [check_main, check_old_report, check_limit, check_no_reference, check_errors],
               "headline_table: pooled rows, change text, older reports, the 12-row limit, a "
               "missing reference and input errors as expected")


if __name__ == "__main__":
    main()
