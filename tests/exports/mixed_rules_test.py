#!/usr/bin/env python3
"""Merged sweeps run under different rules are refused by `report`, every export and load_runs,
and compared with the differing keys listed under --allow-mixed. Two real one-flight sweeps of
quick.json cut to poles x world seed 1: A (Baseline) under the paper's retry protocol, B (Geo)
with retry off, and C (Geo) under A's rules, which merges with A.

  mixed_rules_test.py --bin build/apps/warmstart --source . --work DIR
"""
import contextlib
import io
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from export_test_support import cut_config, run, test_arguments  # noqa: E402

FAILURES = []
RETRY_KEY = "config.flight.retry.enabled"


def check(condition, message):
    if not condition:
        FAILURES.append(message)


def attempt(*args):
    result = subprocess.run(list(args), capture_output=True, text=True)
    return result.returncode, result.stdout, result.stderr


def fly(args, name, retry, planner):
    def edit(c):
        c.update(scenes=["poles"], world_seeds=[1])
        c["flight"]["retry"] = retry
        c["planners"] = [p for p in c["planners"] if p["label"] == planner]
    config = os.path.join(args.work, f"{name}.json")
    cut_config(os.path.join(args.source, "benchmarks/configs/quick.json"), config,
               f"mixed-{name}", edit)
    out = os.path.join(args.work, name)
    run(args.bin, "sweep", config, "--out", out, "--jobs", "1")
    return out


def check_refusals(args, a, b):
    exports = {"markdown": [], "json": ["--format", "json"],
               "csv": ["--format", "csv", "-o", os.path.join(args.work, "x.csv")],
               "planner-arena": ["--format", "planner-arena", "-o", os.path.join(args.work, "x.db")],
               "ompl-log": ["--format", "ompl-log", "-o", os.path.join(args.work, "x.log")],
               "html": ["--format", "html", "-o", os.path.join(args.work, "x.html")]}
    for name, extra in exports.items():
        code, out, err = attempt(args.bin, "report", a, b, *extra)
        check(code == 2, f"{name}: exit {code} for mixed rules, expected 2")
        check(RETRY_KEY in err and f"true in {a}" in err and f"false in {b}" in err,
              f"{name}: the refusal names neither the key nor its values per directory: {err}")
        check("--allow-mixed" in err, f"{name}: the refusal does not say how to override: {err}")
        check(out == "", f"{name}: wrote a table although it refused")
    # Only the retry rule differs: every other key of the two configs is the same.
    code, _, err = attempt(args.bin, "report", a, b)
    keys = [line.split(":")[0].strip() for line in err.splitlines() if line.startswith("  ")]
    check(keys == [RETRY_KEY], f"refusal lists {keys}, expected only {RETRY_KEY}")


def check_allow_mixed(args, a, b):
    code, out, err = attempt(args.bin, "report", a, b, "--allow-mixed")
    check(code == 0, f"--allow-mixed: exit {code}: {err[-500:]}")
    check("Mixed rules" in out, "--allow-mixed: the caption does not say the rules are mixed")
    check(f"- Baseline: {a} ({RETRY_KEY} = true)" in out,
          f"--allow-mixed: Baseline's line of the caption is missing: {out[:600]}")
    check(f"- Geo: {b} ({RETRY_KEY} = false)" in out,
          f"--allow-mixed: Geo's line of the caption is missing: {out[:600]}")
    check("| poles |" in out, "--allow-mixed: no table after the caption")
    code, out, _ = attempt(args.bin, "report", a, b, "--allow-mixed", "--format", "json")
    mixed = json.loads(out).get("mixed_rules", {}) if code == 0 else {}
    check(mixed.get("differing_keys") == [RETRY_KEY], f"--allow-mixed json: {mixed}")
    csv_path = os.path.join(args.work, "mixed.csv")
    code, _, err = attempt(args.bin, "report", a, b, "--allow-mixed", "--format", "csv",
                           "-o", csv_path)
    check(code == 0 and os.path.exists(csv_path), f"--allow-mixed csv: exit {code}")
    check(f"wrote {csv_path}" in err, f"csv: no 'wrote {csv_path}' on stderr: {err}")


def check_load_runs(args, a, b, c):
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    import load_runs
    stderr = io.StringIO()
    try:
        with contextlib.redirect_stderr(stderr):
            load_runs.read_records([a, b])
        check(False, "load_runs: merged mixed rules")
    except SystemExit as e:
        check(RETRY_KEY in str(e) and a in str(e) and b in str(e),
              f"load_runs: the refusal names neither key nor directories: {e}")
    check(len(load_runs.read_records([a, b], allow_mixed=True)) == 2,
          "load_runs allow_mixed: expected both records")
    check(len(load_runs.read_records([a, c])) == 2, "load_runs: refused sweeps of one rule set")
    code, _, err = attempt(sys.executable, os.path.join(args.source, "scripts", "load_runs.py"),
                           a, b)
    check(code != 0 and RETRY_KEY in err, f"load_runs.py: exit {code} for mixed rules: {err}")


def check_same_rules_merge(args, a, c):
    code, out, err = attempt(args.bin, "report", a, c)
    check(code == 0, f"same rules, other planner: refused ({code}): {err}")
    check("Mixed rules" not in out, "same rules: the caption says they are mixed")


def check_sweep_file_rules(args, a, c):
    """A rule only sweep.json holds (the world generator's version) is compared too."""
    copy = os.path.join(args.work, "c-generator")
    shutil.copytree(c, copy)
    path = os.path.join(copy, "sweep.json")
    with open(path) as f:
        sweep = json.load(f)
    sweep["config"]["world_generator"] = 1
    with open(path, "w") as f:
        json.dump(sweep, f)
    code, _, err = attempt(args.bin, "report", a, copy)
    check(code == 2 and "world_generator: 2 in" in err and f"1 in {copy}" in err,
          f"world generator: exit {code}: {err}")


def main():
    args = test_arguments(__doc__)
    a = fly(args, "a", "paper", "Baseline")
    b = fly(args, "b", "off", "Geo")
    c = fly(args, "c", "paper", "Geo")
    check_refusals(args, a, b)
    check_allow_mixed(args, a, b)
    check_load_runs(args, a, b, c)
    check_same_rules_merge(args, a, c)
    check_sweep_file_rules(args, a, c)
    if FAILURES:
        print("\n".join(f"FAILED: {m}" for m in FAILURES))
        sys.exit(1)
    print("mixed rules: refused by report, every export and load_runs; --allow-mixed lists them")


if __name__ == "__main__":
    main()
