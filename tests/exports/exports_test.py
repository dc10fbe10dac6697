#!/usr/bin/env python3
"""End-to-end test of `warmstart report`'s export formats on real sweep output: a 6-flight sweep
(quick.json cut to 2 scenes x 1 world seed) and a small solves sweep are flown, exported as CSV,
a Planner Arena database and OMPL benchmark logs, and read back (pandas through
scripts/load_runs.py, Python's csv and sqlite3, tests/exports/ompl_log_reader.py) to be compared
with the records and with `report --format json`.

  exports_test.py --bin build/apps/warmstart --source . --work DIR
"""
import contextlib
import csv
import io
import json
import math
import os
import shutil
import sqlite3
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from export_test_support import cut_config, run, test_arguments, two_scenes_one_seed  # noqa: E402
from ompl_log_reader import read_log  # noqa: E402

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)


def close(a, b, rel=1e-12):
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(float(a), float(b), rel_tol=rel, abs_tol=1e-15)


def db_runs(db):
    db.row_factory = sqlite3.Row
    return db.execute(
        "SELECT runs.*, plannerConfigs.name AS planner_name, experiments.name AS experiment "
        "FROM runs JOIN plannerConfigs ON runs.plannerid = plannerConfigs.id "
        "JOIN experiments ON runs.experimentid = experiments.id ORDER BY runs.id").fetchall()


def check_flights(args, load_runs, read_records):
    sweep = os.path.join(args.work, "flights")
    config = os.path.join(args.work, "flights.json")
    cut_config(os.path.join(args.source, "benchmarks/configs/quick.json"), config, "exports",
               two_scenes_one_seed)
    run(args.bin, "sweep", config, "--out", sweep, "--jobs", "2")
    records = read_records([sweep])
    check(len(records) == 6, f"flights: {len(records)} records, expected 6")
    by_identity = {(r["scene"], r["planner"], r["world_seed"], r["run_seed"]): r for r in records}

    # CSV: one row per flight, the same columns and values as load_runs' DataFrame.
    csv_path = os.path.join(args.work, "flights.csv")
    run(args.bin, "report", sweep, "--format", "csv", "-o", csv_path)
    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        rows, header = list(reader), reader.fieldnames
    df = load_runs([sweep])
    check(header == list(df.columns), "csv: the header differs from load_runs' columns")
    check(header[:3] == ["sweep", "scene", "planner"], f"csv: leading columns {header[:3]}")
    check(len(rows) == len(records), f"csv: {len(rows)} rows for {len(records)} flights")
    for row, (_, frame_row) in zip(rows, df.iterrows()):
        record = by_identity[(row["scene"], row["planner"], int(row["world_seed"]),
                              int(row["run_seed"]))]
        for key in ("mean_iterations", "mean_replan_time_ms", "trajectory_cost"):
            check(float(row[key]) == record[key], f"csv: {key} of {row['planner']}")
            check(float(frame_row[key]) == record[key], f"load_runs: {key} of {row['planner']}")
        check(row["success"] == ("true" if record["success"] else "false"), "csv: success")
        check(float(row["timing_breakdown_ms.rendering"]) ==
              record["timing_breakdown_ms"]["rendering"], "csv: a nested field")
        check("replan_log" not in header, "csv: a long array became a column")

    # Planner Arena database: one experiment per scene, one config per planner, one run per
    # flight with the record's values, one progress row per replan.
    db_path = os.path.join(args.work, "flights.db")
    run(args.bin, "report", sweep, "--format", "planner-arena", "-o", db_path)
    db = sqlite3.connect(db_path)
    experiments = [r[0] for r in db.execute("SELECT name FROM experiments ORDER BY id")]
    check(experiments == ["exports.poles", "exports.forest"], f"db: experiments {experiments}")
    version = db.execute("SELECT version FROM experiments").fetchone()[0]
    check(version.startswith("warmstart 0."), f"db: version {version!r}")
    planners = [r[0] for r in db.execute("SELECT name FROM plannerConfigs ORDER BY id")]
    check(planners == ["Baseline", "Geo", "NEO"], f"db: planner configs {planners}")
    settings = db.execute("SELECT settings FROM plannerConfigs WHERE name = 'NEO'").fetchone()[0]
    check("initializer = neural\n;" in settings, "db: NEO's settings lack its initializer")
    reasons = dict(db.execute("SELECT value, description FROM enums "
                              "WHERE name = 'failure_reason'").fetchall())
    runs = db_runs(db)
    check(len(runs) == len(records), f"db: {len(runs)} runs for {len(records)} flights")
    for r in runs:
        scene = r["experiment"].split(".")[-1]
        record = by_identity[(scene, r["planner_name"], r["world_seed"], r["run_seed"])]
        check(close(r["time"], record["mean_replan_time_ms"] / 1000), "db: time")
        check(close(r["iterations"], record["mean_iterations"]), "db: iterations")
        check(close(r["cost"], record["trajectory_cost"]), "db: cost")
        check(r["success"] == int(record["success"]), "db: success")
        check(r["solved"] == int(record["failed_replans"] == 0), "db: solved")
        check(reasons[r["failure_reason"]] == (record["failure_reason"] or "none"),
              "db: failure_reason")
        progress = db.execute("SELECT time, iterations, replan_time FROM progress "
                              "WHERE runid = ? ORDER BY time", (r["id"],)).fetchall()
        log = record["replan_log"]
        check(len(progress) == len(log), f"db: {len(progress)} progress rows, {len(log)} replans")
        for (t, iterations, replan_time), replan in zip(progress, log):
            check(close(t, replan["sim_time_s"]) and iterations == replan["iterations"] and
                  close(replan_time, replan["total_wall_ms"] / 1000), "db: a progress row")

    # The JSON planning report's per-cell statistics agree with the database.
    report = json.loads(run(args.bin, "report", sweep, "--format", "json", "--table",
                            "planning"))["planning"]
    for cell in report["cells"]:
        if cell["scene"] == "all":
            continue
        rows = [r for r in runs if r["experiment"] == "exports." + cell["scene"]
                and r["planner_name"] == cell["planner"]]
        successful = [r["iterations"] for r in rows if r["success"] == 1]
        check(len(rows) == cell["flights"], "db vs json: flights")
        check(len(successful) == cell["successes"], "db vs json: successes")
        if successful:
            check(close(sum(successful) / len(successful),
                        cell["iterations"]["mean_successful"], 1e-9), "db vs json: iterations")

    # OMPL logs, one per scene, read back: the same runs and progress as the database.
    log_path = os.path.join(args.work, "flights.log")
    run(args.bin, "report", sweep, "--format", "ompl-log", "-o", log_path)
    for scene in ("poles", "forest"):
        exp = read_log(os.path.join(args.work, f"flights-{scene}.log"))
        check(exp["name"] == f"exports.{scene}", f"log: experiment {exp['name']}")
        check(exp["enums"]["failure_reason"] == [reasons[i] for i in sorted(reasons)],
              "log: the failure_reason enum differs from the database's")
        for planner in exp["planners"]:
            rows = [r for r in runs if r["experiment"] == exp["name"]
                    and r["planner_name"] == planner["name"]]
            check(len(rows) == len(planner["runs"]), f"log: runs of {planner['name']}")
            for row, logged, progress in zip(rows, planner["runs"], planner["progress"]):
                for name, kind in planner["properties"]:
                    value = logged[name]
                    check(close(value or None, row[name]) if kind == "REAL"
                          else (int(value) if value else None) == row[name],
                          f"log: {name} of {planner['name']} in {scene}")
                count = db.execute("SELECT COUNT(*) FROM progress WHERE runid = ?",
                                   (row["id"],)).fetchone()[0]
                check(len(progress) == count, "log: progress samples")
    check_torn_lines(args, sweep, read_records)


def check_torn_lines(args, sweep, read_records):
    """A sweep killed mid-append (a torn final line) reads as its whole records, with a notice,
    in `report`, every export and load_runs; a torn line in the middle is an error at file:line."""
    torn = os.path.join(args.work, "flights-torn")
    shutil.copytree(sweep, torn)
    runs_path = os.path.join(torn, "runs.jsonl")
    with open(runs_path) as f:
        lines = f.readlines()
    notice = f"{runs_path}: 1 torn final line ignored (the run will be redone by --resume)"
    with open(runs_path, "w") as f:
        f.writelines(lines[:-1])
        f.write(lines[-1][:len(lines[-1]) // 2])  # the last record, half written
    for extra in ([], ["--format", "csv"], ["--format", "planner-arena", "-o",
                                             os.path.join(args.work, "torn.db")]):
        result = subprocess.run([args.bin, "report", torn] + extra, capture_output=True,
                                text=True)
        check(result.returncode == 0, f"torn: report {extra} exited {result.returncode}: "
              f"{result.stderr[-500:]}")
        check(notice in result.stderr, f"torn: report {extra} did not say {notice!r}: "
              f"{result.stderr[-500:]}")
    stderr = io.StringIO()
    with contextlib.redirect_stderr(stderr):
        records = read_records([torn])
    check(len(records) == len(lines) - 1, f"torn: load_runs read {len(records)} records")
    check(notice in stderr.getvalue(), f"torn: load_runs said {stderr.getvalue()!r}")

    # The torn line followed by a whole record: line len(lines) is corrupt, not final.
    with open(runs_path, "a") as f:
        f.write(lines[-1])
    where = f"{runs_path}:{len(lines)}"
    result = subprocess.run([args.bin, "report", torn], capture_output=True, text=True)
    check(result.returncode != 0 and where in result.stderr,
          f"torn in the middle: report exited {result.returncode}: {result.stderr[-500:]}")
    try:
        read_records([torn])
        check(False, "torn in the middle: load_runs read it")
    except SystemExit as e:
        check(where in str(e), f"torn in the middle: load_runs said {e}")


def check_solves(args, load_runs, read_records):
    sweep = os.path.join(args.work, "solves")
    config = os.path.join(args.work, "solves.json")

    def edit(c):
        c["world_seeds"] = c["world_seeds"][:1]
        c["solves"]["max_problems_per_flight"] = 3
        c["solves"].pop("timing", None)
        c["planners"] = [p for p in c["planners"] if p["label"] in ("Baseline", "NEO")]
    cut_config(os.path.join(args.source, "benchmarks/configs/neural-solves.json"), config,
               "exports-solves", edit)
    run(args.bin, "sweep", config, "--out", sweep, "--jobs", "2")
    records = read_records([sweep])
    problems = sum(len(r["problems"]) for r in records)
    df = load_runs([sweep])
    check(len(df) == problems, f"solves load_runs: {len(df)} rows for {problems} problems")
    check("problem.iterations" in df.columns, "solves load_runs: no problem.iterations column")
    csv_path = os.path.join(args.work, "solves.csv")
    run(args.bin, "report", sweep, "--format", "csv", "-o", csv_path)
    with open(csv_path, newline="") as f:
        check(sum(1 for _ in csv.DictReader(f)) == problems, "solves csv: rows")
    db_path = os.path.join(args.work, "solves.db")
    run(args.bin, "report", sweep, "--format", "planner-arena", "-o", db_path)
    runs = db_runs(sqlite3.connect(db_path))
    check(len(runs) == problems, f"solves db: {len(runs)} runs for {problems} problems")
    report = json.loads(run(args.bin, "report", sweep, "--format", "json", "--table",
                            "solves"))["solves"]
    for cell in report["cells"]:
        rows = [r for r in runs if r["planner_name"] == cell["planner"]]
        if cell["scene"] != "poles":
            continue
        check(len(rows) == cell["problems"], f"solves db vs json: problems of {cell['planner']}")
        check(close(sum(r["iterations"] for r in rows) / len(rows), cell["iterations_mean"],
                    1e-9), f"solves db vs json: iterations of {cell['planner']}")
        check(close(sum(r["time"] for r in rows) / len(rows), cell["total_ms_mean"] / 1000,
                    1e-9), f"solves db vs json: time of {cell['planner']}")


def main():
    args = test_arguments(__doc__)
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    from load_runs import load_runs, read_records
    check_flights(args, load_runs, read_records)
    check_solves(args, load_runs, read_records)
    if FAILURES:
        print("\n".join(f"FAILED: {m}" for m in FAILURES))
        sys.exit(1)
    print("exports: CSV, Planner Arena database and OMPL logs agree with the records and reports")


if __name__ == "__main__":
    main()
