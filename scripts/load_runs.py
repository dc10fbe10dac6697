#!/usr/bin/env python3
"""Loads warmstart sweep directories into a pandas DataFrame (Debian's python3-pandas).

  from load_runs import load_runs          # with scripts/ on sys.path (or: warmstart.load_runs)
  df = load_runs(["out/paper/planning", "out/paper/planning-extra"])

  scripts/load_runs.py DIR [DIR ...] [--csv FILE] [--allow-mixed]   # a summary, or the CSV

The code is the Python package's warmstart/runs.py (its docstring says what the rows and columns
are); this script loads that file by its path (the source tree's python/warmstart/runs.py, or the
installed share/warmstart/python/warmstart/runs.py), so it needs no built package.
"""
import argparse
import importlib.util
import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
_RUNS = os.path.join(_HERE, "..", "python", "warmstart", "runs.py")
_spec = importlib.util.spec_from_file_location("warmstart_runs", _RUNS)
_runs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_runs)
for _name in dir(_runs):
    if not _name.startswith("__"):
        globals()[_name] = getattr(_runs, _name)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="+")
    parser.add_argument("--csv", help="write the table here as CSV")
    parser.add_argument("--allow-mixed", action="store_true",
                        help="merge directories run under different rules anyway")
    args = parser.parse_args()
    df = load_runs(args.directories, args.allow_mixed)  # noqa: F821 (from runs.py)
    if args.csv:
        df.to_csv(args.csv, index=False)
        print(f"wrote {args.csv}", file=sys.stderr)
    keys = [c for c in ("scene", "planner") if c in df.columns]
    print(f"{len(df)} rows x {len(df.columns)} columns from {', '.join(args.directories)}")
    if keys:
        print(df.groupby(keys, sort=False).size().to_string())


if __name__ == "__main__":
    sys.path.insert(0, _HERE)
    from debian_python import require
    require(("pandas", "python3-pandas"))
    main()
