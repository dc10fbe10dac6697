#!/usr/bin/env python3
"""Loads warmstart sweep directories into a pandas DataFrame (Debian's python3-pandas).

  from load_runs import load_runs          # with scripts/ on sys.path
  df = load_runs(["out/paper/planning", "out/paper/planning-extra"])
  df.groupby(["scene", "planner"])["mean_iterations"].mean()

  scripts/load_runs.py DIR [DIR ...] [--csv FILE]   # a summary, or the table as CSV

One row per flight (warmstart.flight/1 records), or per solved problem (warmstart.solves/1: the
run's fields, then the problem's prefixed "problem."), with the same columns as
`warmstart report DIR --format csv` (docs/formats.md, "CSV"): every scalar field, nested objects
flattened with "." (timing_breakdown_ms.rendering), a numeric array of at most 4 entries as one
column per entry (final_position.0), longer arrays (replan_log, path) left out; the identity
columns first, rows in the sweep's order. Several directories (the shards of one sweep, or
several sweeps) are merged; a torn final line (a sweep still running, or killed mid-append) is
skipped with a notice on stderr, while a malformed line elsewhere, or a run key seen twice, is an
error naming the file and line, as in `warmstart report`.
"""
import argparse
import json
import os
import sys

MAX_EXPANDED_ARRAY = 4
LEADING_COLUMNS = ["sweep", "scene", "planner", "world_seed", "run_seed", "run_index", "success"]


def torn_final_line_notice(path):
    """What readers say of a runs.jsonl whose last line has no newline, as `warmstart report`."""
    return f"{path}: 1 torn final line ignored (the run will be redone by --resume)"


def read_records(directories):
    """The records of every DIR/runs.jsonl, in the sweep's order; exits naming file and line on
    a malformed record or a run key recorded twice."""
    records, seen = [], {}
    for directory in directories:
        path = os.path.join(directory, "runs.jsonl")
        try:
            f = open(path, "rb")  # bytes: a torn line may end inside a UTF-8 character
        except OSError as e:
            sys.exit(f"{path}: cannot open ({e.strerror}; is {directory} a sweep directory?)")
        with f:
            for number, line in enumerate(f, 1):
                if not line.endswith(b"\n"):  # a sweep still running, or killed mid-append
                    print(torn_final_line_notice(path), file=sys.stderr)
                    break
                if not line.strip():
                    continue
                where = f"{path}:{number}"
                try:
                    record = json.loads(line.decode("utf-8"))
                except (UnicodeDecodeError, json.JSONDecodeError) as e:
                    sys.exit(f"{where}: not a JSON record ({e})")
                if not isinstance(record, dict) or not isinstance(record.get("schema"), str):
                    sys.exit(f"{where}: expected a run record with a \"schema\"")
                key = record.get("key")
                if key is not None:
                    if key in seen:
                        sys.exit(f"{where}: run {key} is already recorded at {seen[key]}")
                    seen[key] = where
                records.append(record)
    # The sweep's order (scenes and planners as configured), as `warmstart report`: parallel
    # jobs record in completion order. sorted() is stable, so merged directories keep theirs.
    records.sort(key=lambda r: r.get("sweep_index", 0) if isinstance(r.get("sweep_index"), int)
                 else 0)
    return records


def flatten(value, name="", skip=None, out=None):
    """The scalar leaves of a record as (column, value) pairs, keys sorted as the C++ export."""
    out = [] if out is None else out
    if isinstance(value, dict):
        for key in sorted(value):
            if not name and key == skip:
                continue
            flatten(value[key], f"{name}.{key}" if name else key, None, out)
    elif isinstance(value, list):
        numeric = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value)
        if value and numeric and len(value) <= MAX_EXPANDED_ARRAY:
            for i, x in enumerate(value):
                out.append((f"{name}.{i}", x))
    else:
        out.append((name, value))
    return out


def rows_of(records):
    rows = []
    for record in records:
        if record.get("schema") == "warmstart.solves/1":
            base = flatten(record, skip="problems")
            for problem in record.get("problems") or []:
                rows.append(dict(base + flatten(problem, "problem")))
        else:
            rows.append(dict(flatten(record)))
    return rows


def load_runs(directories):
    """A pandas DataFrame of the sweep(s): one row per flight, or per solved problem."""
    return frame_of(read_records(directories))


def frame_of(records):
    """The DataFrame of records already read (read_records), as load_runs gives it."""
    import pandas as pd
    rows = rows_of(records)
    columns = []
    for row in rows:
        for column in row:
            if column not in columns:
                columns.append(column)
    ordered = [c for c in LEADING_COLUMNS if c in columns]
    ordered += [c for c in columns if c not in ordered]
    return pd.DataFrame(rows, columns=ordered)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="+")
    parser.add_argument("--csv", help="write the table here as CSV")
    args = parser.parse_args()
    df = load_runs(args.directories)
    if args.csv:
        df.to_csv(args.csv, index=False)
    keys = [c for c in ("scene", "planner") if c in df.columns]
    print(f"{len(df)} rows x {len(df.columns)} columns from {', '.join(args.directories)}")
    if keys:
        print(df.groupby(keys, sort=False).size().to_string())


if __name__ == "__main__":
    main()
