#!/usr/bin/env python3
"""The C++ (reports/protocol_check.cc, `warmstart report`) and the Python (python/warmstart/
runs.py, `load_runs.read_records`) checks of mixed rules name the same differing keys, with the
same values per directory. One real two-flight sweep (quick.json cut to poles x world seed 1,
Baseline and Geo) is copied into three directories edited to differ in several kinds of keys:

  A  the sweep as flown; Geo's records carry a key Baseline's lack (A's planners' own);
  B  retry off (a bool), another gradient tolerance (a float written 1e-05), another position
     gain (an array), a key left out (not set), camera.num_threads changed (not a rule), Geo's
     foresight changed (B's planners' own), and in sweep.json the world generator (a rule), the
     name and the flight section (not rules in a flights sweep);
  C  no sweep.json (not compared on its keys), the foresight of every planner changed.

  rule_keys_agree_test.py --bin build/apps/warmstart --source . --work DIR
"""
import contextlib
import io
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from export_test_support import cut_config, run, test_arguments  # noqa: E402
from mixed_rules_test import FAILURES, attempt, check  # noqa: E402

# What the edits below make differ; everything else they change is not a rule, or a planner's own
# in the only other directory that has it.
EXPECTED_KEYS = ["config.controller.position_gain", "config.flight.foresight_s",
                 "config.flight.retry.enabled", "config.flight.yaw_hold_speed_mps",
                 "config.optimizer.gradient_tolerance", "world_generator"]


def fly(args):
    def edit(c):
        c.update(scenes=["poles"], world_seeds=[1])
        c["planners"] = [p for p in c["planners"] if p["label"] in ("Baseline", "Geo")]
    config = os.path.join(args.work, "base.json")
    cut_config(os.path.join(args.source, "benchmarks/configs/quick.json"), config,
               "rule-keys", edit)
    out = os.path.join(args.work, "base")
    run(args.bin, "sweep", config, "--out", out, "--jobs", "1")
    return out


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def derive(base, out, name, edit_record, edit_sweep):
    """A copy of `base` whose records (renamed so that their run keys are new) are changed by
    edit_record(record), and whose sweep.json by edit_sweep(file), or left out when it is None."""
    os.makedirs(out)
    records = read_jsonl(os.path.join(base, "runs.jsonl"))
    with open(os.path.join(out, "runs.jsonl"), "w") as f:
        for record in records:
            record["sweep"] = name
            record["key"] = f"{name}|" + record["key"].split("|", 1)[1]
            edit_record(record)
            f.write(json.dumps(record) + "\n")
    if edit_sweep is not None:
        with open(os.path.join(base, "sweep.json")) as f:
            sweep = json.load(f)
        edit_sweep(sweep)
        with open(os.path.join(out, "sweep.json"), "w") as f:
            json.dump(sweep, f, indent=2)
    return out


def edit_a(record):
    if record["planner"] == "Geo":
        record["config"]["flight"]["geo_only_m"] = 1.0


def edit_b(record):
    config = record["config"]
    config["flight"]["retry"]["enabled"] = False
    config["optimizer"]["gradient_tolerance"] = 1e-05
    config["controller"]["position_gain"] = [5.0, 5.0, 8.0]
    del config["flight"]["yaw_hold_speed_mps"]
    config["camera"]["num_threads"] = 4
    if record["planner"] == "Geo":
        config["flight"]["foresight_s"] = 2.0


def edit_b_sweep(sweep):
    sweep["config"]["world_generator"] = 1
    sweep["config"]["name"] = "b"
    sweep["config"]["flight"] = {"foresight_s": 3.0}


def edit_c(record):
    record["config"]["flight"]["foresight_s"] = 1.5


def refusal_values(message):
    """{key: [(directory, value), ...]} of a refusal's "  key: value in directory; ..." lines."""
    values = {}
    for line in message.splitlines():
        if line.startswith("  ") and not line.startswith("  and "):
            key, rest = line.strip().split(": ", 1)
            values[key] = [tuple(part.strip().split(" in ", 1))
                           for part in rest.split(";") if part.strip()]
    return values


def cpp_differences(args, dirs):
    """The keys and values of `report`'s refusal, checked against its --allow-mixed JSON."""
    code, out, err = attempt(args.bin, "report", *dirs)
    check(code == 2, f"report: exit {code} for mixed rules, expected 2")
    values = refusal_values(err)
    code, out, err = attempt(args.bin, "report", *dirs, "--allow-mixed", "--format", "json")
    check(code == 0, f"report --allow-mixed: exit {code}: {err[-500:]}")
    keys = json.loads(out).get("mixed_rules", {}).get("differing_keys") if code == 0 else None
    check(keys == list(values), f"report --allow-mixed names {keys}, its refusal {list(values)}")
    return values


def python_differences(args, dirs):
    """The keys and values of load_runs.read_records' refusal."""
    sys.path.insert(0, os.path.join(args.source, "scripts"))
    import load_runs
    try:
        with contextlib.redirect_stderr(io.StringIO()):
            load_runs.read_records(dirs)
    except SystemExit as e:
        return refusal_values(str(e))
    check(False, "load_runs.read_records merged mixed rules")
    return {}


def main():
    args = test_arguments(__doc__)
    base = fly(args)
    dirs = [derive(base, os.path.join(args.work, "a"), "rule-keys", edit_a, lambda s: None),
            derive(base, os.path.join(args.work, "b"), "b", edit_b, edit_b_sweep),
            derive(base, os.path.join(args.work, "c"), "c", edit_c, None)]
    cpp = cpp_differences(args, dirs)
    python = python_differences(args, dirs)
    check(sorted(cpp) == EXPECTED_KEYS, f"report names {sorted(cpp)}, expected {EXPECTED_KEYS}")
    check(sorted(python) == EXPECTED_KEYS,
          f"load_runs names {sorted(python)}, expected {EXPECTED_KEYS}")
    check(list(cpp) == list(python), f"report names {list(cpp)}, load_runs {list(python)}")
    for key in sorted(set(cpp) & set(python)):
        check(cpp[key] == python[key],
              f"{key}: report's values {cpp[key]}, load_runs' {python[key]}")
    if FAILURES:
        print("\n".join(f"FAILED: {m}" for m in FAILURES))
        sys.exit(1)
    print(f"rule keys: report and load_runs name the same {len(EXPECTED_KEYS)} differing keys, "
          "with the same values")


if __name__ == "__main__":
    main()
